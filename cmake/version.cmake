# Regenerates build_info.cpp on every build so the recorded git commit is never stale;
# the file is only rewritten (and recompiled) when its content changes.
set(SHAKER_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(shaker_build_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${SHAKER_BUILD_INFO}
    -DVERSION=${PROJECT_VERSION}
    -DCOMPILER=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}
    "-DFLAGS=${CMAKE_CXX_FLAGS_RELEASE} -ffp-contract=off"
    -P ${CMAKE_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${SHAKER_BUILD_INFO}
  COMMENT "Recording git commit")
