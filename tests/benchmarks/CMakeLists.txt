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
curvework_benchmark(bench_solver LIBS curvework_core SOURCES solver_bench.cpp)
curvework_benchmark(bench_fabrication LIBS curvework_core SOURCES fabrication_bench.cpp)

# The workstation under the live solver: a plain program (no Google Benchmark), run under a display.
add_executable(bench_gui_latency gui_latency_bench.cpp)
target_link_libraries(bench_gui_latency PRIVATE curvework_app_gui Qt6::Test)
target_include_directories(bench_gui_latency PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_gui_latency PRIVATE CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
