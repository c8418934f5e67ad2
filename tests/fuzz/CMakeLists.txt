# libFuzzer targets, one per loader, built by `./build.sh fuzz` (clang, CURVEWORK_FUZZ=ON) from
# core's reader sources alone, with AddressSanitizer and UndefinedBehaviorSanitizer. A target
# accepts any input that either loads or is refused with core::InputError; anything else (a
# crash, another exception, a sanitizer report, a hang past libFuzzer's timeout) is a finding.
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
set(FUZZ_LINK -fsanitize=fuzzer,address,undefined)

add_library(curvework_core_io STATIC ${CURVEWORK_CORE_IO_SOURCES})
target_include_directories(curvework_core_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(curvework_core_io PUBLIC ${CURVEWORK_CORE_IO_LIBS})
# The library gets sanitizer instrumentation and coverage, not libFuzzer's main.
target_compile_options(curvework_core_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
target_compile_definitions(curvework_core_io PUBLIC _USE_MATH_DEFINES)

function(curvework_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE curvework_core_io)
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${FUZZ_LINK})
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

foreach(ext obj off ply stl)
  curvework_fuzzer(fuzz_mesh_${ext} fuzz_mesh.cpp FUZZ_MESH_EXT="${ext}")
endforeach()
curvework_fuzzer(fuzz_project fuzz_project.cpp)
curvework_fuzzer(fuzz_library fuzz_library.cpp)
curvework_fuzzer(fuzz_svg fuzz_svg.cpp)
curvework_fuzzer(fuzz_sizing fuzz_sizing.cpp)
curvework_fuzzer(fuzz_stroke fuzz_stroke.cpp)
curvework_fuzzer(fuzz_region fuzz_region.cpp)
