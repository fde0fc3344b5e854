add_library(shaker_phase_scene STATIC phase_scene.cpp phase_scenes.cpp phase_flags.cpp ensemble.cpp)
target_link_libraries(shaker_phase_scene PUBLIC shaker_scene shaker_ranks)
# The scenes' flags and presets, position-independent, for the Python module (which runs
# one scene's run in memory; ensembles stay the commands').
if(pybind11_FOUND)
  add_library(shaker_phase_flags_pic STATIC phase_scenes.cpp phase_flags.cpp)
  target_include_directories(shaker_phase_flags_pic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(shaker_phase_flags_pic PUBLIC shaker_scene_pic)
  set_target_properties(shaker_phase_flags_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

foreach(scene bubble coarsening dense_nucleation tilted)
  string(REPLACE "_" "-" program "shaker-${scene}")
  add_executable(${program} ${scene}_main.cpp)
  target_link_libraries(${program} PRIVATE shaker_phase_scene)
endforeach()

add_executable(shaker-phases reanalysis_main.cpp)
target_link_libraries(shaker-phases PRIVATE shaker_phase_scene)
