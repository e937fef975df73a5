# core: errors, materials, decks, CSV/JSON/HDF5 readers and writers, progress, plots. HDF5 and
# OpenCV stay inside their own small libraries (core_h5, core_plot), so the physics libraries
# that need only core do not see them.
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
hvi_module_files(${dir} core_sources core_headers EXCLUDE h5.cpp h5.hpp plot.cpp plot.hpp)

# core's readers use core_h5 and core_h5 uses core's errors and atomic files: a cycle of two
# static libraries, which CMake links in both orders.
hvi_add_module(core SOURCES ${core_sources} ${HVI_VERSION_CPP} HEADERS ${core_headers}
               DEPS nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt
               PRIVATE_DEPS hvi::core_h5)
target_compile_definitions(hvi_core PRIVATE HVI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(hvi_core hvi_version_stamp)
hvi_add_module(core_h5 SOURCES ${dir}/h5.cpp HEADERS ${dir}/h5.hpp DEPS hvi::core hvi_hdf5)
hvi_add_module(core_plot SOURCES ${dir}/plot.cpp HEADERS ${dir}/plot.hpp DEPS hvi::core hvi_opencv)
