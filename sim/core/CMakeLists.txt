# The physics core: header-only (the pair loop is compiled where a law and a
# dimension are chosen), OpenMP for the threaded pair loop, nothing else.
add_library(jamscale_physics INTERFACE)
target_include_directories(jamscale_physics INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_physics INTERFACE OpenMP::OpenMP_CXX)
set_target_properties(jamscale_physics PROPERTIES EXPORT_NAME physics)
file(GLOB jamscale_physics_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_physics_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
