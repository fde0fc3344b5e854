add_executable(shaker-normal-form main.cpp)
target_link_libraries(shaker-normal-form PRIVATE shaker_scene)
