cmake_minimum_required(VERSION 3.20)
project(jamscale VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The simulator's inner loop is the product's heart: let the compiler use the
# machine's instruction set (rounding, FMA) there. Only there: code that
# shares Eigen types with the Ceres library must be compiled with the flags
# Ceres was built with (Eigen's alignment depends on them). Off for portable
# binaries.
option(JAMSCALE_NATIVE "Compile the simulator for the build machine's CPU (-march=native)" ON)
add_compile_options(-Wall -Wextra)

find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(MPI COMPONENTS CXX)
option(JAMSCALE_MPI "Build the MPI farm for generate (on where MPI is found)" ON)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Provenance: version and git commit baked into the binary, refreshed at
# every build (cmake/version.cmake).
add_custom_target(jamscale_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DDST=${CMAKE_BINARY_DIR}/generated/version.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.h
  COMMENT "Recording the git commit")

add_subdirectory(sim)
add_subdirectory(fit)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
