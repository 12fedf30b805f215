add_subdirectory(ga)
add_subdirectory(pool)
