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
include(GNUInstallDirs)

# The Python module (apps/python): pybind11 and numpy from Debian, for
# Debian's own Python (/usr/bin/python3), whose dist-packages hold them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND Python_FOUND)
  set(jamscale_python_default ON)
else()
  set(jamscale_python_default OFF)
endif()
option(JAMSCALE_PYTHON "Build the Python module jamscale (pybind11)" ${jamscale_python_default})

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

# cmake --install: the command, the libraries jamscale::physics (header-only),
# ::run, ::sim, ::table and ::fit with their headers (sim/CMakeLists.txt), the scenes, and a CMake package for find_package(jamscale).
include(CMakePackageConfigHelpers)
# Two components, two Debian packages (cmake/package.cmake): runtime (the
# command, the scenes, the Python module) and dev (libraries, headers, the
# CMake package).
install(TARGETS jamscale_physics jamscale_run jamscale_sim jamscale_table jamscale_fit EXPORT jamscaleTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale)
install(EXPORT jamscaleTargets NAMESPACE jamscale:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jamscale COMPONENT dev)
configure_package_config_file(cmake/jamscaleConfig.cmake.in ${CMAKE_BINARY_DIR}/jamscaleConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jamscale)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/jamscaleConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/jamscaleConfig.cmake ${CMAKE_BINARY_DIR}/jamscaleConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/jamscale COMPONENT dev)
install(DIRECTORY data/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/jamscale COMPONENT runtime)
include(cmake/package.cmake)

enable_testing()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
