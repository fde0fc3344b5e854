#pragma once
// The van der Waals normal form of Argentina, Clerc & Soto (PRL 89, 044301, their Eq. 4),
//   d_tt u = d_xx (eps u + u^3 - d_xx u + nu d_t u),
// on a periodic domain, as the first-order system
//   d_t u = -d_x j,   d_t j = -d_x (eps u + u^3 - d_xx u) + nu d_xx j.
#include <cmath>
#include <cstddef>

namespace shaker::continuum {

struct NormalFormParameters {
  double eps = -6.6e-4;  // distance from the critical point (eps < 0: two phases)
  double nu = 2;         // viscosity
  double length = 5400;  // periodic domain
  std::size_t points = 1024;  // grid points (even); modes |n| < points / 2 are kept
  double dt = 1;              // time step

  double wavenumber(std::size_t n) const { return 2 * M_PI * double(n) / length; }
  double dx() const { return length / double(points); }
  // The shortest wave kept, k = pi points / length: the one whose rates are largest.
  double shortest_wavenumber() const { return M_PI * double(points) / length; }
};

// The parameter whose size makes the shortest wave's linear rates overflow, or nullptr
// when they stay finite: the propagators multiply two rates and square one, so each rate
// (k^2 each, nu k^2, k^2 eps) must stay below 1e150. Returns "length" (k^4), "nu" or "eps".
inline const char* overflowing_parameter(const NormalFormParameters& p) {
  constexpr double limit = 1e150;
  const double k2 = p.shortest_wavenumber() * p.shortest_wavenumber();
  if (!(4 * k2 * k2 < limit)) return "length";
  if (!(p.nu * k2 < limit)) return "nu";
  if (!(4 * k2 * std::abs(p.eps) < limit)) return "eps";
  return nullptr;
}

}  // namespace shaker::continuum
