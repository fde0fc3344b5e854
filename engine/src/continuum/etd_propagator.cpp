#include "shaker/continuum/etd_propagator.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace shaker::continuum {

namespace {

ModePropagator mode_propagator(const NormalFormParameters& p, double k) {
  const double h = p.dt;
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  m(0, 1) = -k * h;
  m(1, 0) = k * (p.eps + k * k) * h;
  m(1, 1) = -p.nu * k * k * h;
  m.block<2, 2>(0, 2).setIdentity();
  m.block<2, 2>(2, 4).setIdentity();
  const Eigen::Matrix<double, 6, 6> e = m.exp();
  ModePropagator r;
  r.e00 = e(0, 0);
  r.e01 = e(0, 1);
  r.e10 = e(1, 0);
  r.e11 = e(1, 1);
  // Column w of phi1 and phi2 (the explicit term acts on w only), times k and h.
  r.p1u = k * h * e(0, 3);
  r.p1w = k * h * e(1, 3);
  r.p2u = k * h * e(0, 5);
  r.p2w = k * h * e(1, 5);
  return r;
}

// Spectral radius of a real 2x2 matrix. The discriminant is taken as ((a - d) / 2)^2 + b c,
// not tr^2 / 4 - det: at small steps the matrix is near the identity, and the difference
// of two numbers near 1 would leave round-off of 1e-16 under the root, an error of 1e-8
// in the radius, past the check's tolerance.
double spectral_radius(double a, double b, double c, double d) {
  const double tr = a + d, half_gap = (a - d) / 2;
  const std::complex<double> s = std::sqrt(std::complex<double>(half_gap * half_gap + b * c));
  return std::max(std::abs(tr / 2 + s), std::abs(tr / 2 - s));
}

}  // namespace

std::vector<ModePropagator> etd2_propagators(const NormalFormParameters& p) {
  std::vector<ModePropagator> modes(p.points / 2);
  for (std::size_t n = 1; n < modes.size(); ++n) modes[n] = mode_propagator(p, p.wavenumber(n));
  return modes;
}

StabilityCheck check_stability(const NormalFormParameters& p, const std::vector<ModePropagator>& modes,
                               double amplitude) {
  StabilityCheck worst;
  double worst_excess = -1;
  for (const double fraction : {0.25, 0.5, 0.75, 1.0}) {
    const double u = fraction * amplitude, g = 3 * u * u;
    for (std::size_t n = 1; n < modes.size(); ++n) {
      const ModePropagator& m = modes[n];
      const double k = p.wavenumber(n);
      // A1 = e^{hA} + g p1 e_u^T
      const double a00 = m.e00 + g * m.p1u, a01 = m.e01, a10 = m.e10 + g * m.p1w, a11 = m.e11;
      // G = A1 + g p2 e_u^T (A1 - I): e_u^T (A1 - I) is the row (a00 - 1, a01).
      const double g00 = a00 + g * m.p2u * (a00 - 1), g01 = a01 + g * m.p2u * a01;
      const double g10 = a10 + g * m.p2w * (a00 - 1), g11 = a11 + g * m.p2w * a01;
      const double rho = spectral_radius(g00, g01, g10, g11);
      const double b = p.nu * k * k, c = k * k * (p.eps + g + k * k);
      const double growth = (-b + std::sqrt(std::complex<double>(b * b - 4 * c))).real() / 2;
      const double allowed = std::max(1.0, std::exp(2 * p.dt * growth)) + 1e-9;
      // Propagators that overflowed (a huge eps or k) are NaN or infinite: the worst case.
      const double excess = std::isfinite(rho) ? rho / allowed : std::numeric_limits<double>::infinity();
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = {std::isfinite(rho) && rho <= allowed, k, rho, allowed};
      }
    }
  }
  return worst;
}

double stable_time_step_limit(NormalFormParameters p, double amplitude) {
  auto stable = [&](double dt) {
    p.dt = dt;
    return check_stability(p, etd2_propagators(p), amplitude).stable;
  };
  const double start = p.dt;
  double lo = start, hi = start;
  if (stable(start)) {
    for (int i = 0; stable(hi); ++i) {
      if (i == 40) return std::numeric_limits<double>::infinity();
      lo = hi;
      hi *= 10;
    }
  } else {
    for (int i = 0; !stable(lo); ++i) {
      if (i == 30) return 0;
      hi = lo;
      lo /= 10;
    }
  }
  while (hi / lo > 1.001) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace shaker::continuum
