# Known miscompilations of the compiler at hand, each tested by running a small program
# built with the Release flags, and worked around only where it shows.
#
# g++ 12 with AVX-512 (-march=native on AVX-512 machines) vectorizes the straight-line
# initialization of a std::vector<double> from a braced list followed by push_back into
# one broadcast of the first value: {20, 20, 0, 0} then push_back(x) holds 20 20 20 20 x.
# The basic-block (SLP) vectorizer does it; the loop vectorizer, which the engine's hot
# loops use, is not involved.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS "${CMAKE_CXX_FLAGS_RELEASE}")
check_cxx_source_runs([=[
#include <vector>
int main(int argc, char**) {
  std::vector<double> d{20, 20, 0, 0};
  d.push_back(argc);
  return d[2] == 0 && d[3] == 0 && d[4] == argc ? 0 : 1;
}
]=] SHAKER_SLP_VECTORIZER_SOUND)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT SHAKER_SLP_VECTORIZER_SOUND)
  message(STATUS "This compiler miscompiles a braced std::vector<double> with ${CMAKE_CXX_FLAGS_RELEASE}: "
                 "building with -fno-tree-slp-vectorize")
  add_compile_options(-fno-tree-slp-vectorize)
endif()
