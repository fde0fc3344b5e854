#pragma once
// The exponential integrator of the normal form (normal_form_parameters.hpp), one Fourier
// mode at a time. With w_k = i j_k the linear part of mode k is the real 2x2 system
//   d_t (u_k, w_k) = A_k (u_k, w_k),   A_k = [[0, -k], [k (eps + k^2), -nu k^2]],
// integrated exactly, and the cubic term is the explicit part n_k = (0, k (u^3)_k).
// ETDRK2 (Cox & Matthews 2002), with step h:
//   a       = e^{h A} y + h phi1(h A) n(y)
//   y_{n+1} = a + h phi2(h A) (n(a) - n(y)),
// phi1(z) = (e^z - 1) / z, phi2(z) = (e^z - 1 - z) / z^2. The three matrix functions come
// from one exponential of a 6x6 block matrix (Saad 1992):
//   exp [[hA, I, 0], [0, 0, I], [0, 0, 0]] = [[e^{hA}, phi1(hA), phi2(hA)], [0, I, I], [0, 0, I]],
// which stays accurate where A is singular (k = 0, k^2 = -eps) or has a double eigenvalue.
#include <cstddef>
#include <vector>

#include "shaker/continuum/normal_form_parameters.hpp"

namespace shaker::continuum {

// One mode's step: e = e^{hA} (row major), p1 = k h phi1(hA) e_w and p2 = k h phi2(hA) e_w
// (the columns that act on the explicit term, with its factor k folded in).
struct ModePropagator {
  double e00 = 1, e01 = 0, e10 = 0, e11 = 1;
  double p1u = 0, p1w = 0, p2u = 0, p2w = 0;
};

// Modes n = 0 .. points / 2 - 1 (mode 0 is the identity: the mean of u and of j are
// conserved).
std::vector<ModePropagator> etd2_propagators(const NormalFormParameters& p);

// Linear stability of the scheme. About a uniform state u the explicit term linearizes
// to n_k = (0, k g u_k) with g = 3 u^2 (the brief's 3 u^2 k^2 once the k of d_t u = -k w
// is counted), so one step of the linearized scheme is the 2x2 matrix
//   G = A1 + g p2 e_u^T (A1 - I),   A1 = e^{hA} + g p1 e_u^T,
// and the exact linearized mode grows as exp(h Re lambda_+), lambda_+ the larger root of
//   lambda^2 + nu k^2 lambda + k^2 (eps + g + k^2) = 0.
// The step is stable at that amplitude when every mode's spectral radius rho(G) stays
// within max(1, exp(2 h Re lambda_+)) (+1e-9 of round-off): no mode that decays in the
// equation grows in the scheme, and no growing one grows at more than twice its rate.
// The check runs over g = 3 u^2 for u at 1/4, 1/2, 3/4 and 1 of `amplitude` (the
// coefficient varies in space and time between 0 and its largest value).
struct StabilityCheck {
  bool stable = true;
  double worst_wavenumber = 0;     // the mode whose excess is largest
  double worst_amplification = 0;  // its rho(G)
  double allowed_amplification = 1;
};
StabilityCheck check_stability(const NormalFormParameters& p, const std::vector<ModePropagator>& modes,
                               double amplitude);
// The largest time step that passes check_stability at `amplitude`: from p.dt by decades
// up (or down) to a failing (passing) step, then bisection on a logarithmic scale, to
// 0.1%. Returns infinity if steps up to 1e40 p.dt all pass (the search starts from the
// step given, however small).
double stable_time_step_limit(NormalFormParameters p, double amplitude);

}  // namespace shaker::continuum
