cmake_minimum_required(VERSION 3.20)
project(shaker VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# -ffp-contract=off: vector and scalar code paths must round identically, so that the
# trajectory does not depend on how the particle range is split between threads.
add_compile_options(-Wall -Wextra -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")
include(cmake/checks.cmake)
include(cmake/compiler_defects.cmake)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Optional: shaker-eos runs its points, and a phase scene its ensemble's members, over
# MPI ranks when an MPI is found (Debian: libopenmpi-dev openmpi-bin). The sanitizer
# builds turn it off.
option(SHAKER_MPI "Build shaker-eos and the phase scenes' ensembles over MPI when an MPI is found" ON)
if(SHAKER_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# Optional: the Python package (build/python/shaker) where Debian's pybind11 is installed
# (pybind11-dev python3-pybind11, as tools/bootstrap does), built for /usr/bin/python3.
option(SHAKER_PYTHON "Build the Python package when pybind11 is found" ON)
if(SHAKER_PYTHON)
  if(EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(STATUS "shaker: pybind11 not found (pybind11-dev, python3-pybind11): the Python package is not built")
  endif()
endif()

include(cmake/version.cmake)

add_subdirectory(engine)
add_subdirectory(scenarios)
add_subdirectory(bench)
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

enable_testing()
add_subdirectory(tests)
