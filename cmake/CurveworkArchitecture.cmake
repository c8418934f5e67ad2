# The instruction set the build targets. The dense kernels of the Cholesky factorisation
# (Eigen's matrix products) are most of a Newton step at scale. With AVX2 and FMA (-mavx2 -mfma,
# the part of x86-64-v3 that matters here) instead of the plain x86-64 baseline, one
# factorisation of the 3000-circle Hessian (237,000 DOFs) took 142 ms instead of 313 ms on the
# 2-core build machine; built for x86-64-v3, a whole step of that packing took 0.37 s instead of
# 0.48 s (docs/benchmarks.md, "Instruction set").
#
# CURVEWORK_ARCH:
#   auto      x86-64-v3 when the building machine runs it (the build runs where it is built),
#             else the compiler's default;
#   default   the compiler's default (a build to copy to other machines);
#   any other value is passed as -march=VALUE.
# AVX-512 (-march=native here) was 13% faster again in that factorisation alone, but GCC 12
# floods the build with warnings from its own AVX-512 headers, and x86-64-v3 is what nearly
# every machine of the last ten years runs; so it is left to CURVEWORK_ARCH=native.
set(CURVEWORK_ARCH "auto" CACHE STRING "Target instruction set: auto, default, or a -march value")

if(CURVEWORK_ARCH STREQUAL "auto")
  set(_cw_probe ${CMAKE_BINARY_DIR}/CMakeFiles/curvework_arch_probe.cpp)
  file(WRITE ${_cw_probe} [=[
int main() {
  __builtin_cpu_init();
  // The features x86-64-v3 adds that both GCC and clang can ask for (clang 14 has no "movbe").
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") ? 0 : 1;
}
]=])
  try_run(_cw_arch_runs _cw_arch_compiles ${CMAKE_BINARY_DIR}/curvework_arch_probe ${_cw_probe}
          COMPILE_DEFINITIONS -march=x86-64-v3)
  if(_cw_arch_compiles AND _cw_arch_runs EQUAL 0)
    set(CURVEWORK_MARCH x86-64-v3)
  endif()
elseif(NOT CURVEWORK_ARCH STREQUAL "default")
  set(CURVEWORK_MARCH ${CURVEWORK_ARCH})
endif()

if(CURVEWORK_MARCH)
  add_compile_options(-march=${CURVEWORK_MARCH})
  # With AVX, GCC 12 reports Eigen's packet loads in fixed-size blocks whose run-time size it
  # cannot bound as reaching past a Vector3d: a false positive (GCC bug 106247, Eigen issue
  # 2506), in code that the sizes never reach.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-array-bounds)
  endif()
  message(STATUS "Curvework: building for -march=${CURVEWORK_MARCH}")
else()
  message(STATUS "Curvework: building for the compiler's default instruction set")
endif()
