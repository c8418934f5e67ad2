# Google Benchmark targets: built with the project, never run by ctest (speed is measured,
# not asserted). Figures and commands are recorded in docs/benchmarks.md.
function(curvework_benchmark name)
  cmake_parse_arguments(B "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
endfunction()

curvework_benchmark(bench_limit_surface LIBS curvework_core OpenSubdiv::osdCPU SOURCES limit_surface_bench.cpp)
curvework_benchmark(bench_analysis LIBS curvework_core SOURCES analysis_bench.cpp)
curvework_benchmark(bench_manual_drag LIBS curvework_core SOURCES manual_drag_bench.cpp)
# The packed pack-sphere Hessian that the Cholesky benchmarks share.
add_library(curvework_bench_packed_hessian STATIC packed_hessian.cpp)
target_link_libraries(curvework_bench_packed_hessian PUBLIC curvework_core)

# CHOLMOD (libsuitesparse-dev), only to measure our supernodal Cholesky against it. Debian ships
# no CMake config for SuiteSparse 5.12, and puts its headers in /usr/include/suitesparse.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD SHARED IMPORTED)
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
  IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})

curvework_benchmark(bench_solver LIBS curvework_bench_packed_hessian SOURCES solver_bench.cpp)
curvework_benchmark(bench_cholmod LIBS curvework_bench_packed_hessian SuiteSparse::CHOLMOD ${CMAKE_DL_LIBS}
                    SOURCES cholmod_bench.cpp)
curvework_benchmark(bench_fabrication LIBS curvework_core SOURCES fabrication_bench.cpp)

# The workstation under the live solver: a plain program (no Google Benchmark), run under a display.
add_executable(bench_gui_latency gui_latency_bench.cpp)
target_link_libraries(bench_gui_latency PRIVATE curvework_app_gui Qt6::Test)
target_include_directories(bench_gui_latency PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_gui_latency PRIVATE CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
curvework_benchmark(bench_work_pool LIBS curvework_core TBB::tbb SOURCES work_pool_bench.cpp)
curvework_benchmark(bench_sketch LIBS curvework_core SOURCES sketch_bench.cpp)
