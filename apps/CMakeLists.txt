add_subdirectory(hvi)
add_subdirectory(tools)
