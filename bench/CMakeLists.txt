# Google Benchmark target for the simulator's inner loop (not part of ctest).
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE jamscale_sim benchmark::benchmark)
if(JAMSCALE_NATIVE)
  target_compile_options(sim_bench PRIVATE -march=native)
endif()

add_executable(fit_bench fit_bench.cc)
target_include_directories(fit_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(fit_bench PRIVATE jamscale_fit benchmark::benchmark)
add_executable(fit_calibration fit_calibration.cc)
target_include_directories(fit_calibration PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(fit_calibration PRIVATE jamscale_fit)
