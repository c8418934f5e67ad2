# What the readers and file formats need (core's CURVEWORK_CORE_IO_SOURCES); also all the fuzz
# build finds.
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenMesh REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
# SVG import reads XML with tinyxml2 (libtinyxml2-dev); the path data is parsed by our own code.
find_package(tinyxml2 REQUIRED CONFIG)
find_package(CGAL REQUIRED CONFIG)  # mesh repair
