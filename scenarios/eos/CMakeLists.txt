add_executable(shaker-eos main.cpp sweep_options.cpp state_point.cpp sweep.cpp sweep_file.cpp sweep_ranks.cpp parts.cpp
                          report.cpp)
target_link_libraries(shaker-eos PRIVATE shaker_scene shaker_ranks)
