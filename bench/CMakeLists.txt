find_package(nlohmann_json REQUIRED)

# What the benchmarks share: the paper's scene and its relaxed steady state, the machine
# description and the JSON reports, the command-line flags.
add_library(shaker_bench_support STATIC support/paper_scene.cpp support/report.cpp support/state_file.cpp
                                        support/bench_flags.cpp support/core_latency.cpp)
target_include_directories(shaker_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shaker_bench_support PUBLIC shaker_scene nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(shaker-bench-throughput throughput.cpp)
target_link_libraries(shaker-bench-throughput PRIVATE shaker_bench_support CLI11::CLI11)
add_executable(shaker-bench-ed ed_throughput.cpp)
target_link_libraries(shaker-bench-ed PRIVATE shaker_bench_support CLI11::CLI11)

# The effect-cost benchmark, and the bare scene built without any effect's code.
add_executable(shaker-bench-effects effects/effects.cpp)
target_link_libraries(shaker-bench-effects PRIVATE shaker_bench_support shaker_scene)
add_executable(shaker-bench-effects-bare effects/bare.cpp)
target_link_libraries(shaker-bench-effects-bare PRIVATE shaker_bench_support shaker_scene)
add_executable(shaker-bench-peer peer.cpp lammps_scene.cpp)
target_link_libraries(shaker-bench-peer PRIVATE shaker_bench_support CLI11::CLI11)

add_executable(shaker-bench-neighbors neighbors.cpp)
target_link_libraries(shaker-bench-neighbors PRIVATE shaker_bench_support CLI11::CLI11)
