add_executable(shaker-bench-throughput throughput.cpp)
target_link_libraries(shaker-bench-throughput PRIVATE shaker_engine CLI11::CLI11)
add_executable(shaker-bench-ed ed_throughput.cpp)
target_link_libraries(shaker-bench-ed PRIVATE shaker_engine CLI11::CLI11)
