# libFuzzer targets for every reader, built with Debian's clang by scripts/fuzz.sh
# (-DHVI_FUZZ=ON): the readers' sources are compiled here once more with
# coverage instrumentation and ASan+UBSan, so what the fuzzer explores is the
# code the command runs.
set(hvi_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                   -fno-omit-frame-pointer)
file(GLOB hvi_fuzz_core CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/*.cpp)
file(GLOB hvi_fuzz_vallen CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/vallen/*.cpp)
# The scene deck's layer (sim/CMakeLists.txt: sim_scene).
file(GLOB hvi_fuzz_scene CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/sim/scene*.cpp
     ${PROJECT_SOURCE_DIR}/sim/effects.cpp)
add_library(hvi_fuzz_readers STATIC ${hvi_fuzz_core} ${hvi_fuzz_vallen} ${HVI_VERSION_CPP}
                                    ${hvi_fuzz_scene}
                                    ${PROJECT_SOURCE_DIR}/dsp/records.cpp)
target_compile_features(hvi_fuzz_readers PUBLIC cxx_std_20)
target_compile_options(hvi_fuzz_readers PUBLIC ${hvi_fuzz_flags})
target_include_directories(hvi_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hvi_fuzz_readers PRIVATE
                           HVI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(hvi_fuzz_readers hvi_version_stamp)
target_link_libraries(hvi_fuzz_readers PUBLIC hvi_hdf5 hvi_opencv nlohmann_json::nlohmann_json
                      tomlplusplus::tomlplusplus fmt::fmt SQLite::SQLite3 PkgConfig::FLAC
                      pugixml::pugixml)

file(GLOB hvi_fuzz_targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${hvi_fuzz_targets})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hvi_fuzz_readers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
