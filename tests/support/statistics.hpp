#pragma once
// The statistics the tests judge with: the one-sample Kolmogorov-Smirnov test (statistic,
// p-value, the 1% critical value) against a given CDF, the Rayleigh and Gaussian CDFs it
// is used with, the mean with its standard error, and Henderson's pair correlation at
// contact for hard disks.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace shaker::testing {

// ---------------------------------------------------------------- Kolmogorov-Smirnov

// Largest distance between the empirical distribution of `sorted` (ascending) and `cdf`.
template <class Cdf>
double ks_distance_sorted(const std::vector<double>& sorted, Cdf cdf) {
  const double n = static_cast<double>(sorted.size());
  double d = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = cdf(sorted[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

// The same for a sample in any order.
template <class Cdf>
double ks_distance(std::vector<double> sample, Cdf cdf) {
  std::sort(sample.begin(), sample.end());
  return ks_distance_sorted(sample, cdf);
}

// Kolmogorov distribution: P(sqrt(n) D > lambda) for large n, with Numerical Recipes'
// small-n correction of lambda (Press et al., Numerical Recipes, 14.3).
inline double ks_p_value(double d, std::size_t n) {
  const double sn = std::sqrt(static_cast<double>(n));
  const double lambda = (sn + 0.12 + 0.11 / sn) * d;
  if (lambda < 0.2) return 1;
  double sum = 0, sign = 1;
  for (int j = 1; j <= 200; ++j, sign = -sign) {
    const double term = sign * 2 * std::exp(-2.0 * j * j * lambda * lambda);
    sum += term;
    if (std::abs(term) < 1e-300 || std::abs(term) < 1e-16 * std::abs(sum)) break;
  }
  return std::clamp(sum, 0.0, 1.0);
}

// Asymptotic critical value of D at the 1% level, 1.63 / sqrt(n) (Smirnov's limit
// distribution; Numerical Recipes, 14.3).
inline double ks_critical_1pct(std::size_t n) { return 1.63 / std::sqrt(static_cast<double>(n)); }

struct KsResult {
  double d = 0;  // the statistic
  double p = 1;  // P(D this large or larger | the sample follows the CDF)
};

// The test of a sorted sample against `cdf`.
template <class Cdf>
KsResult ks_test_sorted(const std::vector<double>& sorted, Cdf cdf) {
  const double d = ks_distance_sorted(sorted, cdf);
  return {d, ks_p_value(d, sorted.size())};
}

// The flux-weighted Maxwellian (Rayleigh) CDF F(v) = 1 - exp(-v^2 / 2T): the law of the
// thermal wall's outgoing normal speed.
struct RayleighCdf {
  double temperature;
  double operator()(double v) const { return 1 - std::exp(-v * v / (2 * temperature)); }
};

// The CDF of N(0, variance).
struct GaussianCdf {
  explicit GaussianCdf(double variance) : scale(std::sqrt(2 * variance)) {}
  double operator()(double x) const { return 0.5 * std::erfc(-x / scale); }
  double scale;  // sqrt(2 variance)
};

// ---------------------------------------------------------------- means

struct MeanErr {
  double mean = 0, err = 0;
};

// Mean of independent values and its standard error, sqrt(sum (x - mean)^2 / (n - 1) / n)
// (0 for fewer than two values).
inline MeanErr mean_err(const std::vector<double>& v) {
  MeanErr r;
  for (double x : v) r.mean += x / v.size();
  double s2 = 0;
  for (double x : v) s2 += (x - r.mean) * (x - r.mean);
  r.err = v.size() > 1 ? std::sqrt(s2 / (v.size() - 1) / v.size()) : 0;
  return r;
}

// ---------------------------------------------------------------- hard disks

// Henderson's pair correlation at contact of hard disks at area fraction phi,
// g2 = (1 - 7 phi / 16) / (1 - phi)^2 (D. Henderson, Mol. Phys. 30, 971 (1975)).
inline double henderson_g2(double phi) { return (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi)); }

}  // namespace shaker::testing
