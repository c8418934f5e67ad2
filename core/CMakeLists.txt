# curvework_core: geometry, solvers, analysis, file formats. No Qt, no VTK: it runs headless.

# The readers and file formats, which take bytes nobody here wrote: also built alone, with the
# sanitizers, for the fuzz targets (CURVEWORK_FUZZ, see tests/fuzz).
set(CURVEWORK_CORE_IO_SOURCES
  mesh/mesh_validation.cpp
  mesh/mesh_repair.cpp
  mesh/mesh_import.cpp
  mesh/mesh_precheck.cpp
  library/library_curve.cpp
  library/curve_sampling.cpp
  library/curve_library.cpp
  library/svg_path.cpp
  library/svg_io.cpp
  solver/curve_model.cpp
  solver/network.cpp
  solver/network_json.cpp
  solver/sizing_field.cpp
  sketch/sketch_curve.cpp
  sketch/sketch.cpp
  sketch/sketch_fit.cpp
  sketch/sketch_stroke.cpp
  sketch/sketch_weave.cpp
  sketch/sketch_symmetry.cpp
  sketch/spline_surface.cpp
  project/project.cpp project/project_settings.cpp project/starting_project.cpp
  util/atomic_file.cpp
  util/json_text.cpp
  analogy/region_file.cpp
)
list(TRANSFORM CURVEWORK_CORE_IO_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(CURVEWORK_CORE_IO_SOURCES ${CURVEWORK_CORE_IO_SOURCES} PARENT_SCOPE)
set(CURVEWORK_CORE_IO_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json OpenMeshCore tinyxml2::tinyxml2 CGAL::CGAL)
set(CURVEWORK_CORE_IO_LIBS ${CURVEWORK_CORE_IO_LIBS} PARENT_SCOPE)
if(CURVEWORK_FUZZ)
  return()
endif()

add_library(curvework_core STATIC
  ${CURVEWORK_CORE_IO_SOURCES}
  mesh/mesh_topology.cpp
  mesh/mesh_export.cpp
  sketch/iges_export.cpp
  mesh/loop_refine.cpp
  mesh/sample_meshes.cpp
  surface/limit_surface.cpp
  surface/gregory_triangle.cpp
  surface/bezier_triangle.cpp
  surface/surface_tracing.cpp
  surface/limit_tessellation.cpp
  surface/closest_point.cpp
  surface/geodesic_distance.cpp
  surface/heat_geodesics.cpp
  surface/heat_system.cpp
  surface/intrinsic_triangulation.cpp
  library/presets.cpp
  analysis/rod_input.cpp
  analysis/material_presets.cpp
  analysis/rod_contacts.cpp
  analysis/rod_model.cpp
  analysis/rod_energy.cpp
  analysis/rod_statics.cpp
  analysis/modal_analysis.cpp
  analysis/virtual_edges.cpp
  analysis/stability_analysis.cpp
  analysis/probe.cpp
  analysis/network_analysis.cpp
  analysis/network_to_rods.cpp
  solver/energies/bending.cpp
  solver/energies/stretching.cpp
  solver/energies/barrier.cpp
  solver/energies/segment_distance.cpp
  solver/energies/contact.cpp
  solver/energies/targets.cpp
  solver/embedding_surface.cpp
  solver/limit_surface_embedding.cpp
  solver/analytic_surfaces.cpp
  solver/curve_placement.cpp
  solver/network_transfer.cpp
  solver/assembly.cpp
  solver/collision.cpp
  solver/network_energy.cpp
  solver/newton_solver.cpp
  solver/newton_step.cpp
  solver/supernodal_block_solve.cpp
  solver/supernodal_analysis.cpp
  solver/supernodal_cholesky.cpp
  solver/network_queries.cpp
  solver/pack_sphere.cpp
  solver/pack_surface.cpp
  solver/pack_seeding.cpp
  sketch/sketch_adapt.cpp
  sketch/sketch_edit.cpp
  sketch/sketch_loops.cpp
  sketch/sketch_patch.cpp
  sketch/patch_mesh.cpp
  sketch/patch_spline_fit.cpp
  sketch/patch_subdivision.cpp
  sketch/sketch_export.cpp
  analogy/curve_analogy.cpp
  analogy/library_analogy.cpp
  analogy/mesh_slices.cpp
  analogy/slice_deformation.cpp
  analogy/slice_analogy.cpp
  solver/pack_shapes.cpp
  solver/dart_throwing.cpp
  solver/contact_connections.cpp
  fabrication/space_curves.cpp
  fabrication/solid_mesh.cpp
  fabrication/capsule_union.cpp
  fabrication/solid_check.cpp
  fabrication/solid_io.cpp
  fabrication/near_misses.cpp
  fabrication/fabrication.cpp
  fabrication/printability_json.cpp
  project/info_report.cpp
)
curvework_cgal_heat_method_sanitizer_exception(surface/geodesic_distance.cpp)
target_include_directories(curvework_core PUBLIC ${PROJECT_SOURCE_DIR})
curvework_precompile(curvework_core ${CURVEWORK_PCH_CORE})
target_link_libraries(curvework_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore OpenMeshTools CGAL::CGAL CGAL::Eigen3_support OpenSubdiv::osdCPU Spectra::Spectra tinyxml2::tinyxml2
          OpenVDB::openvdb TBB::tbb CGAL::TBB_support lib3mf::lib3mf)
target_compile_definitions(curvework_core PUBLIC _USE_MATH_DEFINES)
