add_subdirectory(subdivkit)
