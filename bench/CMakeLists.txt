# Google Benchmark target for the simulator's inner loop (not part of ctest).
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE jamscale_sim benchmark::benchmark)
if(JAMSCALE_NATIVE)
  target_compile_options(sim_bench PRIVATE -march=native)
endif()
