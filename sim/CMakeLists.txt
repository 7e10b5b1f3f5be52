# The simulator, in four rooms; each arrow points down:
#   scan/  (jamscale_sim)    scenes, the grid of points, point files, campaigns: TOML, HDF5
#     -> run/  (jamscale_run)    one state point: set-up, soft start, shear, measure, analyse; GSL
#          -> core/ (jamscale_physics, header-only)  box, grains, contact laws, lists, pair loop, step
#     -> table/ (jamscale_table)  the table of state points and atomic, checksummed files: HDF5, zlib
# The fitter (fit/) uses table/ only. Headers are included by file name: each
# library puts its own folder on the include path, and they install side by
# side under include/jamscale.
add_subdirectory(core)
add_subdirectory(table)
add_subdirectory(run)
add_subdirectory(scan)
