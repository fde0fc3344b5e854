add_executable(shaker-normal-form main.cpp)
target_link_libraries(shaker-normal-form PRIVATE shaker_scene)
add_executable(shaker-normal-form-diagram diagram_main.cpp)
target_link_libraries(shaker-normal-form-diagram PRIVATE shaker_scene)
