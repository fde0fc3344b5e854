#pragma once
// The mean of independent values and its standard error, sqrt(sum (x - mean)^2 / ((n - 1) n)):
// the error bar of a sweep's point over its blocks, of p_xx over the seeds of a state
// point, and of a figure over an ensemble's members.
#include <cmath>
#include <numeric>
#include <span>

namespace shaker::analysis {

struct MeanError {
  double mean = 0, error = 0;
};

// Mean 0 for no value; error 0 for fewer than two.
inline MeanError mean_error(std::span<const double> v) {
  MeanError r;
  if (v.empty()) return r;
  const double n = double(v.size());
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double s2 = 0;
  for (const double x : v) s2 += (x - r.mean) * (x - r.mean);
  r.error = v.size() > 1 ? std::sqrt(s2 / (n - 1) / n) : 0.0;
  return r;
}

}  // namespace shaker::analysis
