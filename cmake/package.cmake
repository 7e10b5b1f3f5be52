# cpack -G DEB (from build/): two Debian packages from cmake --install's two
# components,
#   jamscale_VERSION_ARCH.deb      the command, the scenes, the Python module;
#                                  Depends from dpkg-shlibdeps (the runtime
#                                  libraries of Ceres, HDF5, GSL, OpenMPI, ...)
#   jamscale-dev_VERSION_ARCH.deb  the static libraries, headers and the CMake
#                                  package, with the -dev packages that
#                                  find_package(jamscale) needs.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME jamscale)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "jamscale developers")
set(CPACK_PACKAGE_CONTACT "jamscale developers <jamscale@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "sheared soft spheres near jamming: simulator and critical-scaling fits")
set(jamscale_description
    "jamscale simulates frictionless dissipative soft spheres under Lees-Edwards shear, tabulates T, S, P and omega "
    "on a (phi, gdot) grid and fits the jamming point phi_J and the critical exponents by data collapse.")
if(JAMSCALE_NATIVE)  # -march=native: the package runs on CPUs like the build machine's only
  string(APPEND jamscale_description " This build is for the CPU it was built on (-march=native); configure with "
                                     "-DJAMSCALE_NATIVE=OFF for a package that runs on any x86-64.")
endif()
set(CPACK_PACKAGE_DESCRIPTION "${jamscale_description}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME jamscale)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${jamscale_description}")
# The report draws with gnuplot.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "gnuplot-nox, python3-matplotlib")
if(JAMSCALE_PYTHON)  # the module is built for this Python and imports numpy
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
      "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~), python3 (<< ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}.999), python3-numpy")
endif()

set(CPACK_DEBIAN_DEV_PACKAGE_NAME jamscale-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "jamscale's libraries for C++ programs: jamscale::sim (the simulator), jamscale::table (the table files) and "
    "jamscale::fit (collapse fits), static, with their headers and a CMake package for find_package(jamscale).")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "jamscale (= ${PROJECT_VERSION}), libceres-dev, libeigen3-dev, libhdf5-dev, libgsl-dev, libtomlplusplus-dev, zlib1g-dev")
include(CPack)
