file(GLOB_RECURSE sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(sim SOURCES ${sim_sources} DEPS hvi::core Eigen3::Eigen OpenMP::OpenMP_CXX)
# No code here reads errno; without it GCC keeps sqrt inside vectorised SPH pair loops.
target_compile_options(hvi_sim PRIVATE -fno-math-errno)
# The solvers keep their implementation types in anonymous namespaces used by their Impl, and
# they and the Eigen-heavy element files are the largest translation units: each compiles on
# its own in a unity build, so two cores share them.
set_source_files_properties(sph/solver.cpp fe/solver.cpp fe/element.cpp fe/element_modes.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
