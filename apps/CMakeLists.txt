add_executable(jamscale
  main.cc
  cli_common.cc
  cmd_simulate.cc
  cmd_collide.cc
  cmd_bench.cc
)
target_include_directories(jamscale PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jamscale PRIVATE jamscale_sim nlohmann_json::nlohmann_json CLI11::CLI11)
set_target_properties(jamscale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
