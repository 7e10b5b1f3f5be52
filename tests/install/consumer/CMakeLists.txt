# A program of a user's own, built against an installed jamscale
# (tests/install/install_test.sh): find_package and the exported targets.
cmake_minimum_required(VERSION 3.20)
project(jamscale_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(jamscale 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE jamscale::sim jamscale::table jamscale::fit)
target_compile_definitions(consumer PRIVATE JAMSCALE_SCENES_DIR="${jamscale_SCENES_DIR}")
