# Views on their own, under Xvfb: rendering through the Qt6/VTK adapter, picking, plots.
function(curvework_view_test name source)
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE curvework_views Qt6::Test)
  target_compile_definitions(${name} PRIVATE CURVEWORK_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/test-screenshots")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT 120 RUN_SERIAL TRUE)  # one active window at a time
endfunction()

curvework_view_test(test_views_surface_view surface_view_test.cpp)
curvework_view_test(test_views_plot plot_widget_test.cpp)
curvework_view_test(test_views_length_field length_field_test.cpp)
