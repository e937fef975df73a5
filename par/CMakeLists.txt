# par: the ranks of one run (MPI when launched by mpirun, one rank otherwise).
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
hvi_module_files(${dir} par_sources par_headers)
hvi_add_module(par SOURCES ${par_sources} HEADERS ${par_headers})
if(HVI_WITH_MPI)
  # The library paths rather than MPI::MPI_C, so that find_package(hvi) needs no FindMPI (whose
  # C component a C++-only consumer cannot look for).
  target_include_directories(hvi_par SYSTEM PRIVATE ${MPI_C_INCLUDE_DIRS})
  target_link_libraries(hvi_par PRIVATE ${MPI_C_LIBRARIES})
  target_compile_definitions(hvi_par PRIVATE HVI_WITH_MPI)
endif()
