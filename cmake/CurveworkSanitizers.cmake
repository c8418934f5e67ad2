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
