add_executable(shaker-eos main.cpp state_point.cpp sweep.cpp sweep_file.cpp parts.cpp report.cpp)
target_link_libraries(shaker-eos PRIVATE shaker_scene shaker_ranks)
