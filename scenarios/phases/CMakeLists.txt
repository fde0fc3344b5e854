add_library(shaker_phase_scene STATIC phase_scene.cpp phase_flags.cpp ensemble.cpp)
target_link_libraries(shaker_phase_scene PUBLIC shaker_scene shaker_ranks)

foreach(scene bubble coarsening dense_nucleation tilted)
  string(REPLACE "_" "-" program "shaker-${scene}")
  add_executable(${program} ${scene}_main.cpp)
  target_link_libraries(${program} PRIVATE shaker_phase_scene)
endforeach()

add_executable(shaker-phases reanalysis_main.cpp)
target_link_libraries(shaker-phases PRIVATE shaker_phase_scene)
