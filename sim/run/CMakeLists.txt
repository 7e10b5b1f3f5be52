# One state point on the physics core: set-up and soft start, shear, the
# measured series and its statistics, g(r), the parameter checks. No file
# formats: sim_bench and the physics-level tests link this and GSL only.
add_library(jamscale_run
  collide.cc
  pair_correlation.cc
  params_check.cc
  params_schema.cc
  run.cc
  series_blocks.cc
  statistics.cc
)
target_include_directories(jamscale_run PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_run PUBLIC jamscale_physics GSL::gsl)
# The production loop is instantiated here (run.cc, collide.cc).
if(JAMSCALE_NATIVE)
  target_compile_options(jamscale_run PRIVATE -march=native)
endif()
set_target_properties(jamscale_run PROPERTIES EXPORT_NAME run POSITION_INDEPENDENT_CODE ON)
file(GLOB jamscale_run_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_run_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
