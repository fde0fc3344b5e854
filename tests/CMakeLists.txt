# One executable per file; each is one ctest entry. Labels: `validation` for long validations
# (not in the default suite, see docs/testing.md).
add_library(shaker_test_main OBJECT test_main.cpp)
target_link_libraries(shaker_test_main PUBLIC doctest::doctest)

function(shaker_test name)
  cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shaker_engine shaker_test_main doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT SHAKER_VALIDATION_DIR=${CMAKE_BINARY_DIR}/validation)
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

shaker_test(restitution_test)
shaker_test(calibration_corners_test)
shaker_test(thermal_wall_test)
shaker_test(neighbor_list_test)
shaker_test(conservation_test)
shaker_test(engine_properties_test)
shaker_test(power_balance_test)
shaker_test(gravity_test)
shaker_test(ed_engine_test)
shaker_test(ed_gravity_test)
shaker_test(normal_form_test)
shaker_test(run_length_test)
shaker_test(checkpoint_damage_test)
shaker_test(hard_cases_test)
shaker_test(tile_sweep_test)
shaker_test(pruned_entries_test)
shaker_test(vibrating_wall_test)
shaker_test(eos_analysis_test)
shaker_test(bubble_dynamics_test)
shaker_test(watchdog_test)
shaker_test(initial_state_test)
shaker_test(state_file_test)
shaker_test(phase_regions_test)
shaker_test(phase_tracker_test)
shaker_test(phase_observer_test)
shaker_test(job_pool_test)
shaker_test(hard_matched_contact_test)
shaker_test(hertz_contact_test)
shaker_test(recipes_test)
target_link_libraries(job_pool_test PRIVATE shaker_scene)
# ARCHITECTURE.md's scene recipe, followed to a minimal scene.
add_executable(recipe_scene recipe_scene.cpp)
target_link_libraries(recipe_scene PRIVATE shaker_scene)
add_test(NAME recipe_scene_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recipe_scene_test.sh $<TARGET_FILE:recipe_scene>)

add_test(NAME cli_bad_input_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh $<TARGET_FILE:shaker-box>)
add_test(NAME output_layout_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_layout_test.sh $<TARGET_FILE:shaker-box> ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME output_safety_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_safety_test.sh $<TARGET_FILE:shaker-box>)
add_test(NAME signals_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals_test.sh $<TARGET_FILE:shaker-box> dem)
add_test(NAME signals_ed_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals_test.sh $<TARGET_FILE:shaker-box> ed)
add_test(NAME run_length_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_length_cli_test.sh $<TARGET_FILE:shaker-box>)
add_test(NAME resume_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:shaker-box> dem)
add_test(NAME resume_ed_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:shaker-box> ed)
add_test(NAME initial_state_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/initial_state_cli_test.sh $<TARGET_FILE_DIR:shaker-box>)
add_test(NAME resume_ed_gravity_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:shaker-box> ed-gravity)
add_test(NAME eos_sweep_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eos_sweep_test.sh $<TARGET_FILE:shaker-eos>)
add_test(NAME eos_parts_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eos_parts_test.sh $<TARGET_FILE:shaker-eos>)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  # One system over ranks: the same bits for 1-4 ranks and 1-2 threads.
  add_executable(dem_ranks_check dem_ranks_check.cpp)
  target_link_libraries(dem_ranks_check PRIVATE shaker_mpi)
  target_include_directories(dem_ranks_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(dem_ranks_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME dem_ranks_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem_ranks_test.sh $<TARGET_FILE:dem_ranks_check> ${MPIEXEC_EXECUTABLE})
  add_test(NAME divided_run_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/divided_run_test.sh $<TARGET_FILE:shaker-box> $<TARGET_FILE:shaker-bubble>
                   ${MPIEXEC_EXECUTABLE})
  add_test(NAME eos_mpi_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eos_mpi_test.sh $<TARGET_FILE:shaker-eos> ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME checkpoint_damage_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_damage_test.sh $<TARGET_FILE:shaker-box>)
shaker_test(haff_validation_test)
set_tests_properties(haff_validation_test PROPERTIES LABELS validation)
shaker_test(eos_validation_test)
set_tests_properties(eos_validation_test PROPERTIES LABELS validation)
shaker_test(hard_cases_long_test)
set_tests_properties(hard_cases_long_test PROPERTIES LABELS validation)
# DEM against the event-driven reference in the paper's tall narrow box: a quick smoke
# version in the default suite, the full one (several t_c, both q, error bars from seeds)
# under the validation label.
add_test(NAME crosscheck_quick_test
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/crosscheck.py ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/validation/crosscheck-quick.h5 --quick)
add_test(NAME crosscheck_validation_test
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/crosscheck.py ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/validation/crosscheck.h5)
set_tests_properties(crosscheck_validation_test PROPERTIES LABELS validation)
# The same for the Hertzian law (docs/contact-laws.md).
add_test(NAME crosscheck_hertz_quick_test
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/crosscheck.py ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/validation/crosscheck-hertz-quick.h5 --quick --contact-law hertz)
add_test(NAME crosscheck_hertz_validation_test
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/crosscheck.py ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_BINARY_DIR}/validation/crosscheck-hertz.h5 --contact-law hertz)
set_tests_properties(crosscheck_hertz_validation_test PROPERTIES LABELS validation)
# The benchmark pipeline at toy sizes (the figures come from tools/bench).
add_test(NAME bench_smoke_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke_test.sh ${CMAKE_BINARY_DIR}/bin
                                       ${CMAKE_SOURCE_DIR})

add_subdirectory(fuzz)
add_test(NAME normal_form_cli_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/normal_form_cli_test.sh $<TARGET_FILE:shaker-normal-form>)
add_test(NAME normal_form_diagram_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/normal_form_diagram_test.sh $<TARGET_FILE:shaker-normal-form-diagram>)
# The paper's Ly = 100 box: monotonic p_xx(n0) at q = 0.0032, a loop at q = 0.007.
foreach(engine ed dem)
  add_test(NAME eos_loop_${engine}_validation_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/eos_loop_validation_test.sh $<TARGET_FILE:shaker-eos> ${engine}
                   ${CMAKE_BINARY_DIR}/validation)
  set_tests_properties(eos_loop_${engine}_validation_test PROPERTIES LABELS validation)
endforeach()
add_test(NAME scene_presets_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scene_presets_test.sh ${CMAKE_BINARY_DIR}/bin)
add_test(NAME ensemble_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_test.sh ${CMAKE_BINARY_DIR}/bin)
add_test(NAME ensemble_member_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_member_test.sh ${CMAKE_BINARY_DIR}/bin)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME ensemble_mpi_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_mpi_test.sh $<TARGET_FILE:shaker-bubble> ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME phases_reanalysis_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/phases_reanalysis_test.sh ${CMAKE_BINARY_DIR}/bin)
# The readers of shaker's own files (shaker-phases, shaker-eos --report, an ensemble's
# members) on damaged and crafted copies: done, or refused in one line.
add_test(NAME readers_damage_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readers_damage_test.sh ${CMAKE_BINARY_DIR}/bin)
# Every binary's own flags: random command lines from each --help, run with --check.
add_test(NAME binaries_fuzz_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/binaries_fuzz_test.sh ${CMAKE_BINARY_DIR}/bin)
# tools/paper: the paper's set in --quick mode (stopped, continued, recorded, checked), and
# the report's CSV and tables against the records of the paper-size runs (docs/paper/).
add_test(NAME paper_pipeline_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_pipeline_test.sh ${CMAKE_BINARY_DIR}/bin)
add_test(NAME paper_report_test COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/paper.py --check
                                        --report ${CMAKE_SOURCE_DIR}/docs/paper)
# The fast presets of the phase-separation scenes show their phenomena, with both engines.
add_test(NAME scenes_validation_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenes_validation_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/validation)
set_tests_properties(scenes_validation_test PROPERTIES LABELS validation)
# The Python package's pytest suite (python/tests), on the module this build made; where
# pybind11 is missing the module is not built, and the suite says so and is skipped.
if(TARGET _shaker)
  add_test(NAME python_test COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python_test PROPERTIES ENVIRONMENT SHAKER_BUILD=${CMAKE_BINARY_DIR})
else()
  add_test(NAME python_test
           COMMAND sh -c "echo 'the Python package was not built (no pybind11-dev, python3-pybind11): skipped'; exit 77")
  set_tests_properties(python_test PROPERTIES SKIP_RETURN_CODE 77)
endif()
