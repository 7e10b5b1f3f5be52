include(GoogleTest)

# jamscale_test(NAME LIBS...): tests/NAME.cc against the libraries it tests,
# so that a test of the physics core links no file formats.
function(jamscale_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE JAMSCALE_BINARY="$<TARGET_FILE:jamscale>"
                                             JAMSCALE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

jamscale_test(contact_test jamscale_physics)
jamscale_test(box_test jamscale_physics)
jamscale_test(neighbour_list_test jamscale_physics)
jamscale_test(pair_loop_test jamscale_physics)
jamscale_test(parallel_test jamscale_physics)
jamscale_test(pair_correlation_test jamscale_run)
jamscale_test(energy_test jamscale_physics)
jamscale_test(collide_test jamscale_run)
jamscale_test(statistics_test jamscale_run)
jamscale_test(steady_state_test jamscale_sim)
jamscale_test(series_blocks_test jamscale_sim)
jamscale_test(cadence_test jamscale_run)
jamscale_test(cli_test nlohmann_json::nlohmann_json)
add_dependencies(cli_test jamscale)
jamscale_test(generate_test jamscale_sim)
jamscale_test(integrity_test jamscale_sim)
add_dependencies(generate_test jamscale)
jamscale_test(fit_test jamscale_fit)
jamscale_test(exponents_test jamscale_fit)
jamscale_test(quality_test jamscale_fit)
jamscale_test(window_stability_test jamscale_fit)
add_dependencies(fit_test jamscale)
jamscale_test(report_test nlohmann_json::nlohmann_json)
add_dependencies(report_test jamscale)
jamscale_test(analysis_test jamscale_fit jamscale_sim)

# Installation as a user meets it (tests/install): cmake --install with a
# program built against the installed package, and the Debian package.
add_test(NAME install.cmake_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer)
add_test(NAME install.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.cmake_package install.deb PROPERTIES TIMEOUT 600 RESOURCE_LOCK install)
