hvi_module_files(${CMAKE_CURRENT_SOURCE_DIR} locate_sources locate_headers)
hvi_add_module(locate SOURCES ${locate_sources} HEADERS ${locate_headers}
               DEPS hvi::core Ceres::ceres Eigen3::Eigen OpenMP::OpenMP_CXX
               PRIVATE_DEPS hvi::core_plot)
