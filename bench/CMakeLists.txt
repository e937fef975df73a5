# One benchmark executable per file bench/<name>_bench.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hvi_source_root hvi::dsp hvi::locate hvi::sim
                                        benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE HVI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
