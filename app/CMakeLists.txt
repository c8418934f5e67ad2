# app/: the two executables, wiring only.
add_library(curvework_app_gui STATIC gui/main_window.cpp gui/main_window_files.cpp gui/library_wiring.cpp gui/network_wiring.cpp gui/analysis_wiring.cpp gui/export_wiring.cpp gui/window_layout.cpp gui/help_dialogs.cpp gui/edit_relaxation.cpp gui/preferences.cpp gui/background_open.cpp gui/surface_display.cpp gui/sketch_wiring.cpp)
set_target_properties(curvework_app_gui PROPERTIES AUTOMOC ON)
curvework_precompile(curvework_app_gui ${CURVEWORK_PCH_QT_WIDGETS})
target_link_libraries(curvework_app_gui PUBLIC curvework_views curvework_commands curvework_plugins Qt6::Widgets)

add_executable(curvework gui/main.cpp)
target_link_libraries(curvework PRIVATE curvework_app_gui)
target_compile_definitions(curvework PRIVATE CURVEWORK_VERSION="${PROJECT_VERSION}")

add_executable(curvework-cli cli/main.cpp cli/cmd_info.cpp cli/cmd_render.cpp cli/cmd_limit.cpp cli/cmd_demo.cpp cli/cmd_library.cpp cli/cmd_pack_sphere.cpp cli/cmd_pack.cpp cli/cmd_analyze.cpp cli/cmd_export.cpp cli/cmd_repair.cpp cli/cmd_sketch.cpp cli/cmd_export_sketch.cpp cli/cmd_analogy.cpp cli/cmd_slice_analogy.cpp)
target_link_libraries(curvework-cli PRIVATE curvework_core curvework_views Qt6::Core)
target_compile_definitions(curvework-cli PRIVATE
  CURVEWORK_VERSION="${PROJECT_VERSION}"
  CURVEWORK_SOURCE_RESOURCES_DIR="${CURVEWORK_RESOURCES_DIR}")
# Both have every macro of the GUI library and a few of their own: its header fits them.
curvework_precompile_like(curvework curvework_app_gui)
curvework_precompile_like(curvework-cli curvework_app_gui)
