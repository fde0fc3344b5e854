#pragma once
// Initial states of the normal form: a uniform u plus small random noise and an optional
// finite localized perturbation, at rest (j = 0).
#include <cstdint>
#include <vector>

#include "shaker/continuum/normal_form_parameters.hpp"

namespace shaker::continuum {

struct InitialProfile {
  double mean = 0;   // mean of u, exact (the perturbations' own mean is removed)
  double noise = 0;  // each grid value gets an independent uniform number in [-noise, noise]
  std::uint64_t seed = 1;
  // A Gaussian dip at the domain's centre: u is lowered by depth exp(-d^2 / (2 width^2)),
  // d the periodic distance to x = length / 2 (a negative depth makes a bump). A dip that
  // takes u below the Maxwell point 0 over a few gradient lengths sqrt(1 / |eps|) is a
  // nucleus of the other phase: it overcomes the nucleation barrier where noise cannot.
  double depth = 0;
  double width = 0;  // 0: no perturbation
};

// u at x_m = m length / points. Noise draws are Philox numbers keyed on (seed, grid
// index): the same seed gives the same bits.
std::vector<double> initial_u(const NormalFormParameters& p, const InitialProfile& profile);

}  // namespace shaker::continuum
