# curvework_plugins: layout modes behind one small interface and a registry.
add_library(curvework_plugins STATIC
  mode_registry.cpp
  inspect/inspect_mode.cpp
  manual/manual_mode.cpp
  manual/manual_mode_edits.cpp
  manual/manual_mode_place.cpp
  manual/manual_panel.cpp
  packing/packing_mode.cpp
  packing/packing_growth.cpp
  packing/packing_panel.cpp
  sketch/sketch_mode.cpp
  sketch/sketch_mode_tools.cpp
  sketch/sketch_mode_patches.cpp
  sketch/sketch_panel.cpp
  slicing/slice_analogy_mode.cpp
  slicing/slice_analogy_panel.cpp
)
set_target_properties(curvework_plugins PROPERTIES AUTOMOC ON)
curvework_precompile(curvework_plugins ${CURVEWORK_PCH_QT_WIDGETS})
target_link_libraries(curvework_plugins PUBLIC curvework_core curvework_commands Qt6::Widgets)
