# GUI and end-to-end tests. They need an X display: `./build.sh test` runs ctest inside xvfb-run.
set(CURVEWORK_SCREENSHOT_DIR ${CMAKE_BINARY_DIR}/test-screenshots)

function(curvework_gui_test name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE curvework_app_gui Qt6::Test)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}"
    CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}"
    CURVEWORK_SCREENSHOT_DIR="${CURVEWORK_SCREENSHOT_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  # Serial: windows of tests running side by side in one X server steal each other's
  # keyboard focus, and shortcuts reach only the active window.
  set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  curvework_share_test_pch(${name} CURVEWORK_GUI_TEST_PCH_OWNER ${CURVEWORK_PCH_QT_WIDGETS} <QTest>
    <QSignalSpy> <QTemporaryDir> <QStandardPaths> <QDir> <QFile>)
endfunction()

curvework_gui_test(test_app_main_window main_window_test.cpp)
curvework_gui_test(test_app_manual_mode manual_mode_test.cpp)
curvework_gui_test(test_app_library_dock library_dock_test.cpp)
curvework_gui_test(test_app_analysis_dock analysis_dock_test.cpp)
curvework_gui_test(test_app_export_gui export_gui_test.cpp)
curvework_gui_test(test_app_preferences preferences_test.cpp)
curvework_gui_test(test_app_network_redraw network_redraw_test.cpp)
curvework_gui_test(test_app_packing_mode packing_mode_test.cpp)
target_link_libraries(test_app_export_gui PRIVATE OpenMeshCore)

# curvework_cli_test(NAME SOURCE TIMEOUT): a QtTest that runs curvework-cli as a script would.
function(curvework_cli_test name source timeout)
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE Qt6::Test curvework_core)
  target_compile_definitions(${name} PRIVATE
    CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}"
    CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}"
    CURVEWORK_CLI="$<TARGET_FILE:curvework-cli>")
  add_dependencies(${name} curvework-cli)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS app TIMEOUT ${timeout})
  curvework_share_test_pch(${name} CURVEWORK_CLI_TEST_PCH_OWNER ${CURVEWORK_PCH_STD} <QTest>
    <QProcess> <QTemporaryDir> <QDir> <QFile> <QJsonDocument> <QJsonObject> <QJsonArray>)
endfunction()

add_executable(test_app_cli cli_test.cpp)
set_target_properties(test_app_cli PROPERTIES AUTOMOC ON)
target_link_libraries(test_app_cli PRIVATE Qt6::Test Qt6::Gui curvework_core)
target_compile_definitions(test_app_cli PRIVATE
  CURVEWORK_TEST_DATA_DIR="${CURVEWORK_TEST_DATA_DIR}"
  CURVEWORK_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}"
  CURVEWORK_CLI="$<TARGET_FILE:curvework-cli>"
  CURVEWORK_GUI="$<TARGET_FILE:curvework>")
add_dependencies(test_app_cli curvework-cli curvework)
add_test(NAME test_app_cli COMMAND test_app_cli)
set_tests_properties(test_app_cli PROPERTIES LABELS gui TIMEOUT 300)

curvework_cli_test(test_app_library_cli library_cli_test.cpp 120)

curvework_cli_test(test_app_limit_cli limit_cli_test.cpp 120)

add_test(NAME no_qt5_linkage COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_qt5.sh
  $<TARGET_FILE:curvework> $<TARGET_FILE:curvework-cli> $<TARGET_FILE:test_app_main_window>)
set_tests_properties(no_qt5_linkage PROPERTIES LABELS app)

curvework_cli_test(test_app_analysis_cli analysis_cli_test.cpp 180)

curvework_cli_test(test_app_pack_sphere_cli pack_sphere_cli_test.cpp 180)

curvework_cli_test(test_app_pack_cli pack_cli_test.cpp 180)

curvework_cli_test(test_app_export_cli export_cli_test.cpp 600)
curvework_gui_test(test_app_sketch_mode sketch_mode_test.cpp)
curvework_gui_test(test_app_slice_analogy_mode slice_analogy_mode_test.cpp)
curvework_cli_test(test_app_sketch_cli sketch_cli_test.cpp 120)
curvework_cli_test(test_app_analogy_cli analogy_cli_test.cpp 120)
curvework_cli_test(test_app_slice_analogy_cli slice_analogy_cli_test.cpp 240)
