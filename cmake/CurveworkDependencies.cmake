# All third-party packages, found once. Every one comes from Debian 12 (see build.sh).
include(CurveworkIoDependencies)
find_package(spectra REQUIRED CONFIG PATHS /usr/share/spectra/cmake)
find_package(CGAL REQUIRED CONFIG)
include(CGAL_Eigen3_support)  # CGAL::Eigen3_support, needed by the heat method
find_package(GTest REQUIRED CONFIG)
find_package(benchmark REQUIRED CONFIG)
find_package(Threads REQUIRED)

# Debian's OpenSubdivConfig.cmake names static libraries it does not ship, so import the
# shared CPU library by hand.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY NAMES osdCPU REQUIRED)
add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
set_target_properties(OpenSubdiv::osdCPU PROPERTIES
  IMPORTED_LOCATION ${OPENSUBDIV_CPU_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${OPENSUBDIV_INCLUDE_DIR})

# Qt6 only. Never Qt5: Debian's VTK Qt module is built against Qt5, so we do not use it.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL Concurrent Test)

# VTK without its Qt module. COMPONENTS are required: without them VTK looks for Qt5, MPI, HDF5.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms FiltersCore FiltersSources FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
  InteractionStyle IOImage)

# Fabrication: OpenVDB 10 (libopenvdb-dev) for the tubes' signed distance field, oneTBB for its
# threads, lib3mf 1.8 (lib3mf-dev, pkg-config only) for 3MF files.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(TBB REQUIRED COMPONENTS tbb)
include(CGAL_TBB_support)  # CGAL::TBB_support: the parallel self-intersection test
# lib3MF.pc asks for -lzip, whose development package lib3mf-dev does not pull in; the shared
# library already links it, so import the library itself.
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
add_library(lib3mf::lib3mf SHARED IMPORTED)
set_target_properties(lib3mf::lib3mf PROPERTIES
  IMPORTED_LOCATION ${LIB3MF_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${LIB3MF_INCLUDE_DIR})
