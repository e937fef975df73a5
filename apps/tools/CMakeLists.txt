# Small programs that build the bundled example data (not installed).
add_executable(hvi_make_examples make_examples.cpp)
target_link_libraries(hvi_make_examples PRIVATE hvi_source_root hvi::dsp hvi::core fmt::fmt)
set_target_properties(hvi_make_examples PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
