# Install and export: `cmake --install <build> --prefix P` puts the static libraries in
# P/lib, the headers in P/include/hvi and the package files in P/lib/cmake/hvi, so that
# another project finds them with find_package(hvi) and links hvi::sim, hvi::locate, ...
# (tests/install checks it with a small consumer).
include(CMakePackageConfigHelpers)
install(TARGETS hvi_hdf5 hvi_opencv EXPORT hviTargets)
set(hvi_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/hvi)
install(EXPORT hviTargets NAMESPACE hvi:: DESTINATION ${hvi_cmake_dir})
configure_package_config_file(cmake/hviConfig.cmake.in ${PROJECT_BINARY_DIR}/hviConfig.cmake
                              INSTALL_DESTINATION ${hvi_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hviConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hviConfig.cmake ${PROJECT_BINARY_DIR}/hviConfigVersion.cmake
        DESTINATION ${hvi_cmake_dir})
if(TARGET hvi)
  install(TARGETS hvi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
