# The table of state points (schema, CSV and HDF5) and the atomic,
# checksummed file writes that every output uses: shared by the simulator's
# scan layer, the fitter (its analyses read tables) and the commands.
find_package(ZLIB REQUIRED)  # crc32 of the integrity checks (atomic_file.h)
add_library(jamscale_table atomic_file.cc table.cc)
target_include_directories(jamscale_table PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_table PUBLIC hdf5::hdf5_cpp hdf5::hdf5 PRIVATE ZLIB::ZLIB)
# Installed as jamscale::table; position independent for the Python module.
set_target_properties(jamscale_table PROPERTIES EXPORT_NAME table POSITION_INDEPENDENT_CODE ON)
file(GLOB jamscale_table_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_table_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
