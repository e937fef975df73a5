file(GLOB locate_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(locate SOURCES ${locate_sources} DEPS hvi::core Ceres::ceres Eigen3::Eigen
               OpenMP::OpenMP_CXX)
