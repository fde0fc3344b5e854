#pragma once
// What every benchmark reports besides its figures: the machine and build they were
// measured on, medians of repeated runs, and a JSON document written so that an existing
// report is never replaced by a partial one.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace shaker::bench {

// CPU model, logical cores, the round trip of a cache line between two cores (measured),
// memory, OS, compiler, flags, commit, date.
nlohmann::json machine_description();

double median(std::vector<double> v);

// The median over repeated runs of one figure, f(run): a member pointer or a function.
template <class Run, class F>
double median_of(const std::vector<Run>& runs, F f) {
  std::vector<double> v;
  for (const Run& r : runs) v.push_back(std::invoke(f, r));
  return median(v);
}

// Writes {"bench", "machine", "parameters", "results"} to `path` (through a temporary
// file renamed at the end). Empty path: nothing.
void write_report(const std::string& path, const std::string& bench, const nlohmann::json& parameters,
                  const nlohmann::json& results);

// One line naming the build, printed first by every benchmark.
void print_build_line(const char* what);

// A benchmark's main: an error (bad input, a state the engine refuses) becomes one line
// naming the program and exit status 1.
template <class Main>
int run_benchmark(const char* program, Main&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace shaker::bench
