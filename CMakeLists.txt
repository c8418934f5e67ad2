cmake_minimum_required(VERSION 3.25)
# C is needed too: VTK's mpi module probes MPI::MPI_C even in a C++ project.
project(Curvework VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CurveworkArchitecture)

# ./build.sh fuzz: only the loaders, with clang's libFuzzer and sanitizers (tests/fuzz).
option(CURVEWORK_FUZZ "Build only the loaders' fuzz targets (clang, libFuzzer)" OFF)
if(CURVEWORK_FUZZ)
  include(CurveworkIoDependencies)
  add_subdirectory(core)
  add_subdirectory(tests/fuzz)
  return()
endif()
include(CurveworkDependencies)
include(CurveworkSanitizers)
include(CurveworkPrecompiledHeaders)

# Our code builds warning-free with these; third-party headers come in as system headers.
add_compile_options(-Wall -Wextra)

enable_testing()
set(CURVEWORK_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources)

add_subdirectory(core)
add_subdirectory(commands)
add_subdirectory(views)
add_subdirectory(plugins)
add_subdirectory(app)
add_subdirectory(tests)
