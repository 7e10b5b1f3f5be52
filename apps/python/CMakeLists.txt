# The Python module: build/python/jamscale (put build/python on PYTHONPATH),
# installed into lib/python3/dist-packages/jamscale (Debian's path for
# /usr/bin/python3). NO_EXTRAS: no link-time optimisation, whose link would
# double the build's longest step.
pybind11_add_module(jamscale_python NO_EXTRAS module.cc)
set_target_properties(jamscale_python PROPERTIES OUTPUT_NAME _jamscale
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/jamscale)
target_include_directories(jamscale_python PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jamscale_python PRIVATE jamscale_tools)
add_dependencies(jamscale_python jamscale_version)
configure_file(jamscale/__init__.py ${CMAKE_BINARY_DIR}/python/jamscale/__init__.py COPYONLY)
set(JAMSCALE_PYTHON_DIR lib/python3/dist-packages/jamscale CACHE STRING "Where cmake --install puts the Python package")
install(TARGETS jamscale_python LIBRARY DESTINATION ${JAMSCALE_PYTHON_DIR} COMPONENT runtime)
install(FILES jamscale/__init__.py DESTINATION ${JAMSCALE_PYTHON_DIR} COMPONENT runtime)
