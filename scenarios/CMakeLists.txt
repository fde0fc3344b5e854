add_subdirectory(box)
