file(GLOB dsp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(dsp SOURCES ${dsp_sources} DEPS hvi::core PkgConfig::FFTW3 Eigen3::Eigen
               OpenMP::OpenMP_CXX)
# Its implementation types live in an anonymous namespace used by a member (unity batches would
# give them external linkage); it is large enough to compile on its own.
set_source_files_properties(morlet.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
