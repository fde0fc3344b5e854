#pragma once
// Pseudo-spectral solver of the normal form (normal_form_parameters.hpp) on a periodic
// grid of `points` values. The state is held as Fourier coefficients of u and w = i j for
// the modes |n| < points / 2 (the Nyquist mode is dropped: d_x has no real value there).
// The linear part is integrated exactly (etd_propagator.hpp), the cubic term by ETDRK2.
// The cube is formed on a grid of 2 x points values, which is exact for the kept modes
// (a cubic term needs twice the modes, the 3/2 rule of a quadratic one), so the solver is
// the Galerkin truncation of the equation: its Lyapunov functional H (lyapunov()) obeys
// dH/dt = -nu int (d_x j)^2 up to the error of the time step.
// Mode 0 is never changed: the mean of u (and of j) is conserved exactly. The result is
// a pure function of the inputs (fixed FFT plans and summation orders).
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "shaker/continuum/etd_propagator.hpp"
#include "shaker/continuum/normal_form_parameters.hpp"
#include "shaker/continuum/spectral_fft.hpp"

namespace shaker::continuum {

class NormalFormSolver {
 public:
  // u and j: grid values at x_m = m length / points. Throws std::invalid_argument for
  // parameters it cannot run (odd or too few points, a non-positive length or step, a
  // negative nu) and for a step that fails check_stability at the amplitude
  // max(max |u|, sqrt(-eps)) x 1.25 (what the state starts at, or separates to, with a
  // margin), naming the step, the limit and the amplitude.
  NormalFormSolver(const NormalFormParameters& p, std::span<const double> u, std::span<const double> j);

  void step();
  void advance(std::uint64_t steps);
  double time() const { return double(steps_) * p_.dt; }
  std::uint64_t steps() const { return steps_; }
  const NormalFormParameters& parameters() const { return p_; }

  std::vector<double> u();  // grid values
  std::vector<double> j();
  double mean_u() const { return u_hat_[0].real(); }
  // H = int (eps u^2 / 2 + u^4 / 4 + (d_x u)^2 / 2 + j^2 / 2) dx, exact for the kept modes
  // (Parseval for the quadratic terms, the 2x grid for u^4).
  double lyapunov();
  // nu int (d_x j)^2 dx = -dH/dt of the equation.
  double dissipation() const;
  // check_stability of this step at `amplitude`.
  StabilityCheck stability_at(double amplitude) const { return check_stability(p_, modes_, amplitude); }
  // The amplitude the constructor checked the step at.
  double checked_amplitude() const { return checked_amplitude_; }

  using Spectrum = std::vector<std::complex<double>>;
  const Spectrum& u_hat() const { return u_hat_; }
  const Spectrum& w_hat() const { return w_hat_; }
  // Continues a saved state (u_hat(), w_hat() and steps() of a solver with the same
  // parameters): the run goes on bit for bit. Throws std::invalid_argument for spectra of
  // another length, non-finite values, or a mean of u that is not real.
  void restore(Spectrum u_hat, Spectrum w_hat, std::uint64_t steps);

 private:
  // out[n] = (u^3)_n for the kept modes of `u_hat` (out[0] = 0: the flux of mode 0 is
  // k_0 (u^3)_0 = 0; the propagator's p1, p2 carry the factor k).
  void cubic_flux(const Spectrum& u_hat, Spectrum& out);
  std::vector<double> to_grid(const Spectrum& hat, std::complex<double> factor);

  NormalFormParameters p_;
  std::vector<ModePropagator> modes_;
  RealFft grid_, padded_;
  Spectrum u_hat_, w_hat_, a_u_, a_w_, n0_, n1_;
  std::uint64_t steps_ = 0;
  double checked_amplitude_ = 0;
};

// The limit on u's amplitude the solver checks its step at.
double checked_amplitude(const NormalFormParameters& p, std::span<const double> u);

}  // namespace shaker::continuum
