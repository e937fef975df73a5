# par: the ranks of one run (MPI when launched by mpirun, one rank otherwise).
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
hvi_module_files(${dir} par_sources par_headers)
hvi_add_module(par SOURCES ${par_sources} HEADERS ${par_headers})
if(HVI_WITH_MPI)
  target_link_libraries(hvi_par PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hvi_par PRIVATE HVI_WITH_MPI)
endif()
