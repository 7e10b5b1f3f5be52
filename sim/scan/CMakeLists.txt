# Scans of state points: scene files (TOML), the grid and its schedule, point
# files and checkpoints (HDF5), campaigns. jamscale::sim for users: it brings
# the run layer and the physics core with it.
add_library(jamscale_sim campaign.cc grid.cc point_file.cc scene.cc)
target_include_directories(jamscale_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_sim PUBLIC jamscale_run jamscale_table tomlplusplus::tomlplusplus)
set_target_properties(jamscale_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON)
file(GLOB jamscale_sim_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_sim_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
