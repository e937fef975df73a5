# hvi::build_version(): "0.1.0 (git v0.1.0-12-gabcdef0-dirty)", refreshed at
# every build by hvi_version_stamp; core (and the fuzz readers) compile it.
set(HVI_VERSION_CPP ${PROJECT_BINARY_DIR}/generated/hvi_version.cpp)
set(hvi_version_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HVI_VERSION_CPP}
                     -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${hvi_version_args})
add_custom_target(hvi_version_stamp BYPRODUCTS ${HVI_VERSION_CPP}
                  COMMAND ${CMAKE_COMMAND} ${hvi_version_args} VERBATIM)
set_source_files_properties(${HVI_VERSION_CPP} PROPERTIES GENERATED ON SKIP_UNITY_BUILD_INCLUSION ON)
