add_subdirectory(model)
add_subdirectory(estimation)
add_subdirectory(control)
