# The hvi Python module: the package python/hvi (pure Python: argument handling,
# result objects) around the extension hvi._hvi (pybind11). Both land in
# ${CMAKE_BINARY_DIR}/python/hvi, so PYTHONPATH=<build>/python imports hvi from
# the build tree. docs/python.md describes the API.
#
# The bindings are split into small files (pybind11 is compile-heavy: one file
# per module keeps the two CI cores busy and a change recompiles one of them);
# no unity batches here. inputs.cpp is the command's own TRACES/SENSORS
# reader, so hvi.read_traces reads exactly what `hvi pick TRACES` reads.
pybind11_add_module(hvi_python MODULE NO_EXTRAS
                    module.cpp convert.cpp bind_io.cpp bind_dispersion.cpp bind_signal.cpp
                    bind_locate.cpp bind_simulate.cpp ${PROJECT_SOURCE_DIR}/apps/hvi/inputs.cpp)
target_link_libraries(hvi_python PRIVATE hvi_source_root hvi::dsp hvi::locate hvi::sim hvi::vallen
                                         fmt::fmt)
target_compile_definitions(hvi_python PRIVATE HVI_VERSION="${PROJECT_VERSION}")
set(hvi_python_dir ${CMAKE_BINARY_DIR}/python/hvi)
set_target_properties(hvi_python PROPERTIES OUTPUT_NAME _hvi LIBRARY_OUTPUT_DIRECTORY
                      ${hvi_python_dir} UNITY_BUILD OFF)
# The static libraries' symbols (fmt, the hvi modules) stay inside the module:
# another extension loaded beside it may carry its own copies.
target_link_options(hvi_python PRIVATE -Wl,--exclude-libs,ALL)

# The pure-Python part, copied beside the extension (configure_file re-runs
# cmake when a file changes).
file(GLOB hvi_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hvi/*.py)
foreach(source ${hvi_python_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${hvi_python_dir}/${name} COPYONLY)
endforeach()
