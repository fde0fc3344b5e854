#pragma once
// One-sample Kolmogorov-Smirnov test against the flux-weighted Maxwellian (Rayleigh) CDF
// F(v) = 1 - exp(-v^2 / 2T), the law of the thermal wall's outgoing normal speed.
#include <algorithm>
#include <cmath>
#include <vector>

namespace shaker::testing {

inline double ks_distance_rayleigh(std::vector<double> v, double temperature) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = 1 - std::exp(-v[i] * v[i] / (2 * temperature));
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

// Asymptotic critical value at the 1% level, 1.63 / sqrt(n) (Smirnov's limit
// distribution; Press et al., Numerical Recipes, 14.3).
inline double ks_critical_1pct(std::size_t n) { return 1.63 / std::sqrt(static_cast<double>(n)); }

}  // namespace shaker::testing
