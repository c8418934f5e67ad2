curvework_test(test_core_mesh core LIBS curvework_core GTest::gtest_main SOURCES
  mesh_import_test.cpp
  mesh_topology_test.cpp
  mesh_repair_test.cpp
  mesh_realworld_test.cpp
  sample_meshes_test.cpp)
curvework_test(test_core_library core LIBS curvework_core GTest::gtest_main SOURCES
  library_sampling_test.cpp
  library_svg_test.cpp
  library_file_test.cpp)
curvework_test(test_core_project core LIBS curvework_core GTest::gtest_main SOURCES
  project_test.cpp
  atomic_file_test.cpp)
curvework_test(test_core_surface core LIBS curvework_core GTest::gtest_main SOURCES
  limit_surface_test.cpp
  surface_tracing_test.cpp
  closest_point_test.cpp)
curvework_test(test_core_analysis core LIBS curvework_core GTest::gtest_main SOURCES
  analysis_rod_energy_test.cpp
  analysis_statics_test.cpp
  analysis_modal_test.cpp
  analysis_contacts_test.cpp
  analysis_weakness_test.cpp
  analysis_probe_test.cpp
  analysis_network_test.cpp
  analysis_materials_test.cpp)
curvework_test(test_core_solver core LIBS curvework_core CGAL::CGAL GTest::gtest_main SOURCES
  solver_energies_test.cpp
  solver_network_test.cpp
  solver_network_json_test.cpp
  solver_chain_rule_test.cpp
  solver_mechanics_test.cpp
  solver_contact_test.cpp
  solver_sparse_cholesky_test.cpp)
curvework_test(test_core_network_transfer core LIBS curvework_core GTest::gtest_main SOURCES
  network_transfer_test.cpp)
# Separate: CGAL's shortest-path reference compiles slowly.
curvework_test(test_core_geodesic core LIBS curvework_core CGAL::CGAL GTest::gtest_main SOURCES
  geodesic_test.cpp heat_geodesics_test.cpp)
curvework_test(test_core_pack core LIBS curvework_core CGAL::CGAL GTest::gtest_main SOURCES
  solver_pack_surface_test.cpp solver_pack_mode_test.cpp)
curvework_test(test_core_fabrication core LIBS curvework_core OpenMeshCore GTest::gtest_main SOURCES
  fabrication_solid_test.cpp
  fabrication_io_test.cpp
  fabrication_report_test.cpp)
curvework_test(test_core_fabrication_networks core LIBS curvework_core GTest::gtest_main SOURCES
  fabrication_network_test.cpp)
curvework_test(test_core_sketch core LIBS curvework_core GTest::gtest_main GTest::gmock SOURCES
  sketch_curve_test.cpp sketch_network_test.cpp sketch_patch_test.cpp sketch_sculpt_test.cpp)
curvework_test(test_core_iges core LIBS curvework_core GTest::gtest_main SOURCES iges_test.cpp)
curvework_test(test_core_analogy core LIBS curvework_core GTest::gtest_main GTest::gmock SOURCES curve_analogy_test.cpp
  mesh_slices_test.cpp slice_analogy_test.cpp)
