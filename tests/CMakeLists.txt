# One test executable per area, each registered with a label per folder, so that
# `ctest -L core` runs the headless part without a display.
include(GoogleTest)

set(CURVEWORK_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# curvework_test(NAME LABEL LIBS... SOURCES ...): a GoogleTest executable with one label (a
# list would not survive gtest_discover_tests: its second element became a property name).
function(curvework_test name label)
  cmake_parse_arguments(T "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}"
    CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${label}")
  curvework_share_test_pch(${name} CURVEWORK_CORE_TEST_PCH_OWNER ${CURVEWORK_PCH_CORE_TESTS})
endfunction()

add_subdirectory(core)
add_subdirectory(commands)
add_subdirectory(plugins)
add_subdirectory(views)
add_subdirectory(app)
add_subdirectory(benchmarks)
