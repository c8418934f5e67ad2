# Commands need a QCoreApplication (signals, timers) but no display.
add_executable(test_commands document_test.cpp autosave_test.cpp live_solver_test.cpp main.cpp)
target_link_libraries(test_commands PRIVATE curvework_commands Qt6::Test GTest::gtest GTest::gmock)
target_compile_definitions(test_commands PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}" CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
add_executable(test_commands_library library_commands_test.cpp main.cpp)
target_link_libraries(test_commands_library PRIVATE curvework_commands Qt6::Test GTest::gtest GTest::gmock)
target_compile_definitions(test_commands_library PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}" CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
gtest_discover_tests(test_commands_library DISCOVERY_MODE PRE_TEST PROPERTIES LABELS commands
  ENVIRONMENT QT_QPA_PLATFORM=offscreen)
gtest_discover_tests(test_commands DISCOVERY_MODE PRE_TEST PROPERTIES LABELS commands
  ENVIRONMENT QT_QPA_PLATFORM=offscreen)
