# The 3D view on its own: rendering through the Qt6/VTK adapter, picking, wireframe toggle.
add_executable(test_views_surface_view surface_view_test.cpp)
set_target_properties(test_views_surface_view PROPERTIES AUTOMOC ON)
target_link_libraries(test_views_surface_view PRIVATE curvework_views Qt6::Test)
target_compile_definitions(test_views_surface_view PRIVATE
  CURVEWORK_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/test-screenshots")
add_test(NAME test_views_surface_view COMMAND test_views_surface_view)
set_tests_properties(test_views_surface_view PROPERTIES LABELS gui TIMEOUT 120)

add_executable(test_views_plot plot_widget_test.cpp)
set_target_properties(test_views_plot PROPERTIES AUTOMOC ON)
target_link_libraries(test_views_plot PRIVATE curvework_views Qt6::Test)
target_compile_definitions(test_views_plot PRIVATE
  CURVEWORK_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/test-screenshots")
add_test(NAME test_views_plot COMMAND test_views_plot)
set_tests_properties(test_views_plot PROPERTIES LABELS gui TIMEOUT 60)
