file(GLOB_RECURSE sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE sim_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
hvi_add_module(sim SOURCES ${sim_sources} HEADERS ${sim_headers}
               DEPS hvi::core Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE_DEPS hvi::core_h5 hvi_hdf5)
# No code here reads errno; without it GCC keeps sqrt inside vectorised SPH pair loops.
target_compile_options(hvi_sim PRIVATE -fno-math-errno)
# The SPH pair pass (every term combination x three instruction sets), the constitutive
# update (every model set), the FE solver and the Eigen-heavy element files are the largest
# translation units: each compiles on its own in a unity build, so two cores share them.
set_source_files_properties(sph/pair_pass.cpp sph/constitutive.cpp fe/solver.cpp fe/element.cpp
                            fe/element_modes.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
