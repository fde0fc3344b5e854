set(SHAKER_EOS_SOURCES command.cpp sweep_options.cpp state_point.cpp sweep.cpp sweep_file.cpp sweep_ranks.cpp
    parts.cpp report.cpp)
add_library(shaker_eos STATIC ${SHAKER_EOS_SOURCES})
target_link_libraries(shaker_eos PUBLIC shaker_scene shaker_ranks)
add_executable(shaker-eos main.cpp)
target_link_libraries(shaker-eos PRIVATE shaker_eos)
# The position-independent copy for the Python module (shaker.eos.sweep).
if(pybind11_FOUND)
  add_library(shaker_eos_pic STATIC ${SHAKER_EOS_SOURCES})
  target_link_libraries(shaker_eos_pic PUBLIC shaker_scene_pic shaker_ranks_pic)
  set_target_properties(shaker_eos_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
