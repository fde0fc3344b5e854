# The flag and config parser's fuzz target. Every build replays the seed corpus through it
# (a default test, so also under the sanitizers of tools/sanitize); with SHAKER_FUZZ
# (clang) it is also linked with libFuzzer, for tools/fuzz.
add_library(shaker_scene_options_fuzz OBJECT scene_options_fuzz.cpp)
target_link_libraries(shaker_scene_options_fuzz PUBLIC shaker_scene)

add_executable(scene_options_fuzz_replay replay_main.cpp)
target_link_libraries(scene_options_fuzz_replay PRIVATE shaker_scene_options_fuzz)
set_target_properties(scene_options_fuzz_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME scene_options_corpus_test
         COMMAND scene_options_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(SHAKER_FUZZ)
  add_executable(scene_options_fuzz $<TARGET_OBJECTS:shaker_scene_options_fuzz>)
  target_link_libraries(scene_options_fuzz PRIVATE shaker_scene)
  target_link_options(scene_options_fuzz PRIVATE -fsanitize=fuzzer)
  set_target_properties(scene_options_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()

# libFuzzer itself, in the validation tier of the ordinary build: a fixed number of inputs
# from a fixed seed, so the run is the same on every machine (tools/fuzz builds
# build-fuzz/ with clang first, and exits 77, a skip, where there is no clang).
if(NOT SHAKER_FUZZ)
  add_test(NAME scene_options_fuzz_test COMMAND ${CMAKE_SOURCE_DIR}/tools/fuzz)
  set_tests_properties(scene_options_fuzz_test PROPERTIES LABELS "validation;fuzz" SKIP_RETURN_CODE 77)
endif()
