# cpack -G DEB (from build/): jamscale_VERSION_ARCH.deb with everything that
# cmake --install puts under /usr. Depends is computed by dpkg-shlibdeps from
# the binary and the Python module (the runtime libraries of Ceres, HDF5, GSL,
# OpenMPI, ...). A package for other machines wants -DJAMSCALE_NATIVE=OFF.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME jamscale)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "jamscale developers")
set(CPACK_PACKAGE_CONTACT "jamscale developers <jamscale@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "sheared soft spheres near jamming: simulator and critical-scaling fits")
set(CPACK_PACKAGE_DESCRIPTION
    "jamscale simulates frictionless dissipative soft spheres under Lees-Edwards shear, tabulates T, S, P and omega "
    "on a (phi, gdot) grid and fits the jamming point phi_J and the critical exponents by data collapse.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The report draws with gnuplot; the Python package imports numpy; the static
# libraries and headers need the -dev packages to link against.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libceres-dev, libhdf5-dev, libgsl-dev, libtomlplusplus-dev, python3-matplotlib")
if(JAMSCALE_PYTHON)  # the module is built for this Python and imports numpy
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~), python3 (<< ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}.999), python3-numpy")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
endif()
include(CPack)
