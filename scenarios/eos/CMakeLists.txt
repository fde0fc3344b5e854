add_executable(shaker-eos main.cpp state_point.cpp sweep.cpp)
target_link_libraries(shaker-eos PRIVATE shaker_scene)
