# Checks on the project's own code: warnings as errors, and sanitizers. Both are
# directory-wide options, so they must be included before the targets are declared; the
# third-party headers come in as system includes (imported targets, /usr/include), where
# warnings are not reported, so -Werror only judges this project's code.

# Off by default so that a newer compiler with new warnings still builds; tools/test
# (the default suite and CI) turns it on.
option(SHAKER_WERROR "Treat warnings in the project's code as errors" OFF)
if(SHAKER_WERROR)
  add_compile_options(-Werror)
endif()

# A comma-separated -fsanitize list: address, undefined, address,undefined, or thread.
set(SHAKER_SANITIZE "" CACHE STRING "Sanitizers for the project's targets (address,undefined or thread; empty: none)")
if(SHAKER_SANITIZE)
  string(REPLACE "," ";" sanitizers "${SHAKER_SANITIZE}")
  foreach(s IN LISTS sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "SHAKER_SANITIZE: unknown sanitizer '${s}' (address, undefined, thread, leak)")
    endif()
  endforeach()
  if("thread" IN_LIST sanitizers AND "address" IN_LIST sanitizers)
    message(FATAL_ERROR "SHAKER_SANITIZE: thread and address cannot be combined; use two build directories")
  endif()
  # Frame pointers give the reports whole stacks at little cost; a UBSan finding stops the
  # program (non-zero exit) so that a test cannot pass over it.
  set(SHAKER_SANITIZE_FLAGS -fsanitize=${SHAKER_SANITIZE} -fno-omit-frame-pointer)
  if("undefined" IN_LIST sanitizers)
    list(APPEND SHAKER_SANITIZE_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${SHAKER_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${SHAKER_SANITIZE})
endif()

# The fuzz build (tools/fuzz): libFuzzer's coverage instrumentation on every target, and
# the fuzz target linked with libFuzzer's main (tests/fuzz). Clang only.
option(SHAKER_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(SHAKER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SHAKER_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
