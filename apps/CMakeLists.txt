# What the commands compute, apart from their command lines: shared by the
# jamscale command and the Python module (python/).
add_library(jamscale_tools STATIC cli_common.cc figure.cc fit_tools.cc simulate_tools.cc)
target_include_directories(jamscale_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jamscale_tools PUBLIC jamscale_sim jamscale_table jamscale_fit nlohmann_json::nlohmann_json CLI11::CLI11)
set_target_properties(jamscale_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(jamscale_tools jamscale_version)

add_executable(jamscale
  main.cc
  cmd_simulate.cc
  cmd_collide.cc
  cmd_bench.cc
  cmd_blocking.cc
  cmd_fit.cc
  cmd_generate.cc
  budget.cc
  cmd_pipeline.cc
  cmd_report.cc
  cmd_scenes.cc
  report.cc
  report_analyses.cc
  structure_figures.cc
  merge.cc
  mpi_farm.cc
)
target_include_directories(jamscale PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jamscale PRIVATE jamscale_tools)
if(MPI_CXX_FOUND AND JAMSCALE_MPI)
  target_link_libraries(jamscale PRIVATE MPI::MPI_CXX)
  target_compile_definitions(jamscale PRIVATE JAMSCALE_HAVE_MPI)
endif()
set_target_properties(jamscale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(jamscale jamscale_version)
# The shipped scenes: beside an installed binary (PREFIX/share/jamscale), else
# the checkout's data/ (apps/cmd_pipeline.cc).
target_compile_definitions(jamscale PRIVATE JAMSCALE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                            JAMSCALE_INSTALL_DATA_DIR="${CMAKE_INSTALL_DATADIR}/jamscale")
install(TARGETS jamscale RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The default scene, embedded so that `jamscale pipeline --out DIR` runs
# without any file (scripts/demo).
file(READ ${CMAKE_SOURCE_DIR}/data/scenes/demo.toml JAMSCALE_DEMO_SCENE)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/demo_scene.h.in ${CMAKE_BINARY_DIR}/generated/demo_scene.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/scenes/demo.toml)

if(JAMSCALE_PYTHON)
  add_subdirectory(python)
endif()
