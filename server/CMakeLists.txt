add_subdirectory(ga)
