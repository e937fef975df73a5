file(GLOB dsp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(dsp SOURCES ${dsp_sources} DEPS hvi::core PkgConfig::FFTW3 Eigen3::Eigen
               OpenMP::OpenMP_CXX)
