# The collapse-fitting library: Ceres, our own templated master-curve spline.
# Of the simulator it knows only the table of state points (sim/table), which
# the paper's analyses read.
find_package(Ceres REQUIRED)
find_package(Eigen3 REQUIRED)
add_library(jamscale_fit collapse.cc consistency.cc window_stability.cc exponents.cc quality_collapse.cc power_law.cc
            analysis_rheology.cc analysis_structure.cc analysis_windows.cc)
target_include_directories(jamscale_fit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/jamscale>)
target_link_libraries(jamscale_fit PUBLIC Ceres::ceres Eigen3::Eigen GSL::gsl jamscale_table)
# Installed as jamscale::fit; position independent for the Python module.
set_target_properties(jamscale_fit PROPERTIES EXPORT_NAME fit POSITION_INDEPENDENT_CODE ON)
file(GLOB jamscale_fit_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
install(FILES ${jamscale_fit_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jamscale COMPONENT dev)
