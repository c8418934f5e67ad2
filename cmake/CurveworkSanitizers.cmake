# ./build.sh asan|tsan: the whole build instrumented, in its own build directory.
#   address: AddressSanitizer + UndefinedBehaviorSanitizer, any finding stops the test
#   thread:  ThreadSanitizer
set(CURVEWORK_SANITIZE "" CACHE STRING "Sanitizer build: empty, address or thread")
set_property(CACHE CURVEWORK_SANITIZE PROPERTY STRINGS "" address thread)

if(CURVEWORK_SANITIZE STREQUAL "address")
  set(_cw_sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined)
elseif(CURVEWORK_SANITIZE STREQUAL "thread")
  set(_cw_sanitize -fsanitize=thread)
elseif(NOT CURVEWORK_SANITIZE STREQUAL "")
  message(FATAL_ERROR "CURVEWORK_SANITIZE must be empty, address or thread, not '${CURVEWORK_SANITIZE}'")
endif()

if(_cw_sanitize)
  # -O1 -g1: the reports' line tables without full debug info, and an instrumented CGAL/OpenVDB
  # build in a fraction of -O3's compile time. GCC's -Wmaybe-uninitialized misfires on
  # instrumented code (in OpenMesh's headers), so that one warning is off here only.
  add_compile_options(${_cw_sanitize} -fno-omit-frame-pointer -O1 -g1 -Wno-maybe-uninitialized)
  add_link_options(${_cw_sanitize})
endif()

# CGAL 5.5's Eigen_sparse_matrix default constructor leaves m_is_symmetric uninitialised, and
# the heat method's build() swaps such a matrix (Heat_method_3/Surface_mesh_geodesic_distances_3.h:
# m_mass_matrix.swap(M)): UBSan's bool check reports the load. The value is overwritten by the
# swap and never read, so only that check is off, only where the heat method is compiled.
function(curvework_cgal_heat_method_sanitizer_exception source)
  if(CURVEWORK_SANITIZE STREQUAL "address")
    # Its own flags: the target's precompiled header (built with -fsanitize=bool) would not fit.
    set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool
                                SKIP_PRECOMPILE_HEADERS ON)
  endif()
endfunction()
