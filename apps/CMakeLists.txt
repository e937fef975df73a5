add_subdirectory(hvi)
