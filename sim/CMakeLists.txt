add_library(jamscale_sim
  campaign.cc
  collide.cc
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
target_include_directories(jamscale_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jamscale_sim PUBLIC GSL::gsl OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus jamscale_table)
if(JAMSCALE_NATIVE)
  target_compile_options(jamscale_sim PRIVATE -march=native)
endif()
