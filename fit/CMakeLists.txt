# The collapse-fitting library (issue: collapse fitting with Ceres) lands here.
add_library(jamscale_fit INTERFACE)
target_include_directories(jamscale_fit INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
