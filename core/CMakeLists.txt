file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(core SOURCES ${core_sources} ${HVI_VERSION_CPP}
               DEPS hvi_hdf5 hvi_opencv nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                    fmt::fmt)
target_compile_definitions(hvi_core PRIVATE HVI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(hvi_core hvi_version_stamp)
