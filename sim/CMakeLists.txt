file(GLOB_RECURSE sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(sim SOURCES ${sim_sources} DEPS hvi::core Eigen3::Eigen OpenMP::OpenMP_CXX)
# No code here reads errno; without it GCC keeps sqrt inside vectorised SPH pair loops.
target_compile_options(hvi_sim PRIVATE -fno-math-errno)
