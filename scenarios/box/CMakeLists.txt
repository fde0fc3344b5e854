add_executable(shaker-box main.cpp)
target_link_libraries(shaker-box PRIVATE shaker_scene)
