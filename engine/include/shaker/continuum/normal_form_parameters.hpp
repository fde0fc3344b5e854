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
};

}  // namespace shaker::continuum
