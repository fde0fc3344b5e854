set(SHAKER_SCENE_SOURCES common/scene_options.cpp common/scene_validation.cpp common/scene_layering.cpp
    common/scene_preset.cpp common/progress.cpp common/scene_record.cpp common/row_run.cpp common/output_flags.cpp
    common/array_task.cpp)
add_library(shaker_scene STATIC ${SHAKER_SCENE_SOURCES})
target_include_directories(shaker_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# A scene runs under an MPI launcher as one system divided over the ranks (ranks.hpp).
target_link_libraries(shaker_scene PUBLIC shaker_engine shaker_ranks CLI11::CLI11)
# The position-independent copy for the Python module (engine/CMakeLists.txt says why).
if(pybind11_FOUND)
  add_library(shaker_scene_pic STATIC ${SHAKER_SCENE_SOURCES})
  target_include_directories(shaker_scene_pic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(shaker_scene_pic PUBLIC shaker_engine_pic shaker_ranks_pic CLI11::CLI11)
  set_target_properties(shaker_scene_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# The processes of a sweep or an ensemble: MPI ranks where an MPI is found, else one.
# The Python module's copy is position-independent and always single-process: a Python
# program that wants ranks runs the command under mpirun.
if(MPI_CXX_FOUND)
  add_library(shaker_ranks STATIC common/ranks_mpi.cpp)
  target_link_libraries(shaker_ranks PUBLIC shaker_mpi MPI::MPI_CXX)
else()
  add_library(shaker_ranks STATIC common/ranks_single.cpp)
endif()
target_include_directories(shaker_ranks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shaker_ranks PUBLIC shaker_engine TBB::tbb)
if(pybind11_FOUND)
  add_library(shaker_ranks_pic STATIC common/ranks_single.cpp)
  target_include_directories(shaker_ranks_pic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(shaker_ranks_pic PUBLIC shaker_engine_pic TBB::tbb)
  set_target_properties(shaker_ranks_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(box)
add_subdirectory(eos)
add_subdirectory(normal_form)
add_subdirectory(phases)
