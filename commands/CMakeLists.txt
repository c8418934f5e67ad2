# curvework_commands: the Document and its undo commands. QtCore/QtGui only (QUndoStack is in
# QtGui in Qt 6), no widgets.
add_library(curvework_commands STATIC
  document.cpp
  mesh_commands.cpp
  library_commands.cpp
  document_library.cpp
  autosave.cpp
  live_solver.cpp
  network_commands.cpp
  document_network.cpp
  document_sizing.cpp
  document_sketch.cpp
)
set_target_properties(curvework_commands PROPERTIES AUTOMOC ON)
curvework_precompile(curvework_commands ${CURVEWORK_PCH_QT_CORE})
target_link_libraries(curvework_commands PUBLIC curvework_core Qt6::Core Qt6::Gui)
