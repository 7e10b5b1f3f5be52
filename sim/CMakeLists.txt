add_library(jamscale_sim
  campaign.cc
  collide.cc
  contact.cc
  dispersion.cc
  params_check.cc
  grid.cc
  pair_correlation.cc
  point_file.cc
  run.cc
  scene.cc
  series_blocks.cc
  statistics.cc
)
target_include_directories(jamscale_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_sim PUBLIC GSL::gsl OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus jamscale_table)
if(JAMSCALE_NATIVE)
  target_compile_options(jamscale_sim PRIVATE -march=native)
endif()
# Installed as jamscale::sim (cmake/jamscaleConfig.cmake.in); position
# independent so that the Python module can link it.
set_target_properties(jamscale_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON)
file(GLOB jamscale_sim_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_sim_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
