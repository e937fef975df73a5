# The hvi command: one main and one file per subcommand (cmd_<name>.cpp).
file(GLOB hvi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hvi ${hvi_sources})
target_link_libraries(hvi PRIVATE hvi_source_root hvi::dsp hvi::locate hvi::sim hvi::study hvi::vallen CLI11::CLI11
                                  fmt::fmt)
set_target_properties(hvi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The subcommands share heavy headers (CLI11, nlohmann-json, the module APIs):
# compiled in two unity batches they are parsed twice instead of once per file.
set_target_properties(hvi PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
