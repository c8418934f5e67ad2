# curvework_views: VTK 3D views, docks, panels (QtWidgets + VTK). VTK is linked PRIVATE and
# kept out of public headers, so app/ never sees it.
add_library(curvework_views STATIC
  surface_scene.cpp
  network_display.cpp
  surface_view.cpp
  surface_view_overlays.cpp
  slice_curves_scene.cpp
  analogy_dialog.cpp
  sketch_scene.cpp
  surface_view_camera.cpp
  surface_view_window.cpp
  offscreen_render.cpp
  length_field.cpp
  preferences_dialog.cpp
  properties_panel.cpp
  curve_canvas.cpp
  curve_library_dock.cpp
  plot_widget.cpp
  analysis_panel.cpp
  analysis_comparison.cpp
  solid_preview.cpp
  virtual_edge_paths.cpp
  export_dialog.cpp
  print_panel.cpp
)
set_target_properties(curvework_views PROPERTIES AUTOMOC ON)
curvework_precompile(curvework_views ${CURVEWORK_PCH_QT_WIDGETS}
  <vtkSmartPointer.h> <vtkNew.h> <vtkActor.h> <vtkPolyData.h> <vtkPoints.h> <vtkRenderer.h>)
target_link_libraries(curvework_views
  PUBLIC curvework_core Qt6::Widgets Qt6::OpenGL
  PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS curvework_views MODULES ${VTK_LIBRARIES})
