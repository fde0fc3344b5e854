set(SHAKER_ENGINE_SOURCES
  src/state/particles.cpp
  src/contact/contact_spec.cpp
  src/contact/restitution_calibration.cpp
  src/contact/hertz_calibration.cpp
  src/neighbor/cell_binning.cpp
  src/neighbor/cell_list.cpp
  src/neighbor/kd_tree_list.cpp
  src/neighbor/once_within_tiles.cpp
  src/init/initial_state.cpp
  src/init/state_file.cpp
  src/io/h5_file.cpp
  src/io/run_output.cpp
  src/io/run_files.cpp
  src/io/durable_files.cpp
  src/util/digest.cpp
  src/continuum/spectral_fft.cpp
  src/continuum/etd_propagator.cpp
  src/continuum/normal_form.cpp
  src/continuum/normal_form_diagnostics.cpp
  src/continuum/normal_form_initial.cpp
  src/continuum/normal_form_stability.cpp
  src/io/checkpoint.cpp
  src/io/checkpoint_formats.cpp
  src/io/checkpoint_integrity.cpp
  src/io/checkpoint_validation.cpp
  src/ed/cell_grid.cpp
  src/ed/ed_settings.cpp
  src/ed/ed_engine.cpp
  src/ed/ed_engine_state.cpp
  src/analysis/curve_fit.cpp
  src/analysis/equation_of_state.cpp
  src/analysis/bubble_dynamics.cpp
  src/analysis/phase_regions.cpp
  src/analysis/phase_tracker.cpp
  src/observe/phase_observer.cpp
  ${SHAKER_BUILD_INFO})
# Eigen's AVX-512 paths trip a false positive in GCC 12 (clang has no such warning, and
# warns about the unknown option).
set_source_files_properties(src/contact/restitution_calibration.cpp src/analysis/curve_fit.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# The same for Eigen's matrix exponential in the normal form's propagator.
set_source_files_properties(src/continuum/etd_propagator.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# The engine's library: shaker_engine for the executables, and where the Python package
# is built a position-independent copy for its module (the executables' own code stays as
# it is benchmarked: -fPIC would let the ED engine's functions be interposed, and so not
# inlined).
function(shaker_engine_library name)
  add_library(${name} STATIC ${SHAKER_ENGINE_SOURCES})
  add_dependencies(${name} shaker_build_info)
  target_include_directories(${name} PUBLIC include ${NANOFLANN_INCLUDE_DIR} ${RANDOM123_INCLUDE_DIR}
    PRIVATE ${HDF5_INCLUDE_DIRS})
  target_include_directories(${name} SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
  target_link_libraries(${name} PUBLIC TBB::tbb Eigen3::Eigen ${HDF5_C_LIBRARIES} ${XXHASH_LIBRARY}
    PRIVATE PkgConfig::FFTW3)
  target_compile_definitions(${name} PUBLIC ${HDF5_DEFINITIONS})
endfunction()

shaker_engine_library(shaker_engine)
if(pybind11_FOUND)
  shaker_engine_library(shaker_engine_pic)
  set_target_properties(shaker_engine_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# One system over MPI ranks (dem/tile_ranks.hpp): the engine's collective operations over
# MPI, where an MPI is found.
if(MPI_CXX_FOUND)
  add_library(shaker_mpi STATIC src/dem/mpi_transport.cpp)
  target_link_libraries(shaker_mpi PUBLIC shaker_engine MPI::MPI_CXX)
endif()
