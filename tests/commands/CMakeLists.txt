# Commands need a QCoreApplication (signals, timers) but no display.
add_executable(test_commands document_test.cpp autosave_test.cpp live_solver_test.cpp undo_property_test.cpp
  sketch_commands_test.cpp main.cpp)
target_link_libraries(test_commands PRIVATE curvework_commands Qt6::Test GTest::gtest GTest::gmock)
target_compile_definitions(test_commands PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}" CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
curvework_precompile(test_commands ${CURVEWORK_PCH_QT_CORE} <gtest/gtest.h> <gmock/gmock.h> <QTest>)
add_executable(test_commands_library library_commands_test.cpp main.cpp)
target_link_libraries(test_commands_library PRIVATE curvework_commands Qt6::Test GTest::gtest GTest::gmock)
target_compile_definitions(test_commands_library PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}" CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
gtest_discover_tests(test_commands_library DISCOVERY_MODE PRE_TEST PROPERTIES LABELS commands
  ENVIRONMENT QT_QPA_PLATFORM=offscreen)
gtest_discover_tests(test_commands DISCOVERY_MODE PRE_TEST PROPERTIES LABELS commands
  ENVIRONMENT QT_QPA_PLATFORM=offscreen)

# Crash safety: a helper process that the tests kill with SIGKILL.
add_executable(crash_helper crash_helper.cpp)
target_link_libraries(crash_helper PRIVATE curvework_commands)
target_compile_definitions(crash_helper PRIVATE CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}")
add_executable(test_commands_crash crash_test.cpp main.cpp)
target_link_libraries(test_commands_crash PRIVATE curvework_commands Qt6::Test GTest::gtest)
target_compile_definitions(test_commands_crash PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}" CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}"
  CURVEWORK_CRASH_HELPER="$<TARGET_FILE:crash_helper>")
add_dependencies(test_commands_crash crash_helper)
gtest_discover_tests(test_commands_crash DISCOVERY_MODE PRE_TEST PROPERTIES LABELS commands TIMEOUT 300
  ENVIRONMENT QT_QPA_PLATFORM=offscreen)
curvework_precompile_like(test_commands_library test_commands)
curvework_precompile_like(test_commands_crash test_commands)
