hvi_module_files(${CMAKE_CURRENT_SOURCE_DIR} dsp_sources dsp_headers)
hvi_add_module(dsp SOURCES ${dsp_sources} HEADERS ${dsp_headers}
               DEPS hvi::core PkgConfig::FFTW3 Eigen3::Eigen OpenMP::OpenMP_CXX
               PRIVATE_DEPS hvi::core_plot)
# Its implementation types live in an anonymous namespace used by a member (unity batches would
# give them external linkage); it is large enough to compile on its own.
set_source_files_properties(morlet.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
