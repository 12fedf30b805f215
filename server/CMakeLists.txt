add_subdirectory(ga)
add_subdirectory(store)
add_subdirectory(pool)
