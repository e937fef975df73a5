# hvi::study: grids of runs of one scene, their convergence and cost (hvi study).
hvi_module_files(${CMAKE_CURRENT_SOURCE_DIR} study_sources study_headers)
hvi_add_module(study SOURCES ${study_sources} HEADERS ${study_headers}
               DEPS hvi::core hvi::sim_scene hvi::par PRIVATE_DEPS hvi::sim hvi::core_plot)
