#include "shaker/continuum/normal_form.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace shaker::continuum {

namespace {
std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_parameters(const NormalFormParameters& p, std::size_t u_size, std::size_t j_size) {
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
  };
  require(p.points >= 8 && p.points % 2 == 0, "grid of " + std::to_string(p.points) + " points: needs an even number >= 8");
  require(std::isfinite(p.length) && p.length > 0, "length " + str(p.length) + " must be positive");
  require(std::isfinite(p.dt) && p.dt > 0, "time step " + str(p.dt) + " must be positive");
  require(std::isfinite(p.nu) && p.nu >= 0, "nu " + str(p.nu) + " must not be negative");
  require(std::isfinite(p.eps), "eps " + str(p.eps) + " is not finite");
  require(u_size == p.points && j_size == p.points, "initial u and j need " + std::to_string(p.points) + " values");
}
}  // namespace

double checked_amplitude(const NormalFormParameters& p, std::span<const double> u) {
  double largest = std::sqrt(std::max(-p.eps, 0.0));
  for (const double v : u) largest = std::max(largest, std::abs(v));
  return 1.25 * largest;
}

NormalFormSolver::NormalFormSolver(const NormalFormParameters& p, std::span<const double> u,
                                   std::span<const double> j)
    : p_(p), grid_((check_parameters(p, u.size(), j.size()), p.points)), padded_(2 * p.points) {
  for (const double v : u)
    if (!std::isfinite(v)) throw std::invalid_argument("initial u is not finite");
  for (const double v : j)
    if (!std::isfinite(v)) throw std::invalid_argument("initial j is not finite");
  modes_ = etd2_propagators(p_);
  checked_amplitude_ = continuum::checked_amplitude(p_, u);
  if (const StabilityCheck s = check_stability(p_, modes_, checked_amplitude_); !s.stable) {
    const double limit = stable_time_step_limit(p_, checked_amplitude_);
    throw std::invalid_argument("time step " + str(p_.dt) + " is beyond the stability limit " + str(limit) +
                                " of the scheme for |u| up to " + str(checked_amplitude_) + " (mode k = " +
                                str(s.worst_wavenumber) + " would grow by " + str(s.worst_amplification) +
                                " per step)");
  }
  const std::size_t kept = p_.points / 2;
  auto transform = [&](std::span<const double> values, std::complex<double> factor) {
    std::copy(values.begin(), values.end(), grid_.values().begin());
    grid_.forward();
    Spectrum hat(kept);
    for (std::size_t n = 0; n < kept; ++n) hat[n] = factor * grid_.spectrum()[n] / double(p_.points);
    return hat;
  };
  u_hat_ = transform(u, 1);
  w_hat_ = transform(j, {0, 1});  // w = i j
  u_hat_[0] = u_hat_[0].real();
  a_u_.resize(kept);
  a_w_.resize(kept);
  n0_.resize(kept);
  n1_.resize(kept);
}

void NormalFormSolver::restore(Spectrum u_hat, Spectrum w_hat, std::uint64_t steps) {
  const std::size_t kept = p_.points / 2;
  if (u_hat.size() != kept || w_hat.size() != kept)
    throw std::invalid_argument("saved spectra of " + std::to_string(u_hat.size()) + " and " +
                                std::to_string(w_hat.size()) + " modes, not " + std::to_string(kept));
  for (const Spectrum* hat : {&u_hat, &w_hat})
    for (const std::complex<double>& c : *hat)
      if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) throw std::invalid_argument("saved spectrum is not finite");
  if (u_hat[0].imag() != 0) throw std::invalid_argument("saved mean of u is not real");
  u_hat_ = std::move(u_hat);
  w_hat_ = std::move(w_hat);
  steps_ = steps;
}

void NormalFormSolver::cubic_flux(const Spectrum& u_hat, Spectrum& out) {
  auto spectrum = padded_.spectrum();
  std::fill(spectrum.begin(), spectrum.end(), 0.0);
  std::copy(u_hat.begin(), u_hat.end(), spectrum.begin());
  padded_.inverse();
  for (double& v : padded_.values()) v = v * v * v;
  padded_.forward();
  const double norm = 1.0 / double(padded_.size());
  out[0] = 0;
  for (std::size_t n = 1; n < out.size(); ++n) out[n] = norm * spectrum[n];
}

void NormalFormSolver::step() {
  const std::size_t kept = u_hat_.size();
  cubic_flux(u_hat_, n0_);
  for (std::size_t n = 1; n < kept; ++n) {
    const ModePropagator& m = modes_[n];
    a_u_[n] = m.e00 * u_hat_[n] + m.e01 * w_hat_[n] + m.p1u * n0_[n];
    a_w_[n] = m.e10 * u_hat_[n] + m.e11 * w_hat_[n] + m.p1w * n0_[n];
  }
  a_u_[0] = u_hat_[0];
  cubic_flux(a_u_, n1_);
  for (std::size_t n = 1; n < kept; ++n) {
    const ModePropagator& m = modes_[n];
    const std::complex<double> d = n1_[n] - n0_[n];
    u_hat_[n] = a_u_[n] + m.p2u * d;
    w_hat_[n] = a_w_[n] + m.p2w * d;
  }
  ++steps_;
}

void NormalFormSolver::advance(std::uint64_t steps) {
  for (std::uint64_t i = 0; i < steps; ++i) step();
}

std::vector<double> NormalFormSolver::to_grid(const Spectrum& hat, std::complex<double> factor) {
  auto spectrum = grid_.spectrum();
  std::fill(spectrum.begin(), spectrum.end(), 0.0);
  for (std::size_t n = 0; n < hat.size(); ++n) spectrum[n] = factor * hat[n];
  spectrum[0] = spectrum[0].real();
  grid_.inverse();
  return {grid_.values().begin(), grid_.values().end()};
}

std::vector<double> NormalFormSolver::u() { return to_grid(u_hat_, 1); }
std::vector<double> NormalFormSolver::j() { return to_grid(w_hat_, {0, -1}); }  // j = -i w

double NormalFormSolver::lyapunov() {
  // int |f|^2 dx = length (|f_0|^2 + 2 sum_{n >= 1} |f_n|^2) for the kept modes.
  double u2 = std::norm(u_hat_[0]), ux2 = 0, j2 = std::norm(w_hat_[0]);
  for (std::size_t n = 1; n < u_hat_.size(); ++n) {
    const double k = p_.wavenumber(n);
    u2 += 2 * std::norm(u_hat_[n]);
    ux2 += 2 * k * k * std::norm(u_hat_[n]);
    j2 += 2 * std::norm(w_hat_[n]);
  }
  auto spectrum = padded_.spectrum();
  std::fill(spectrum.begin(), spectrum.end(), 0.0);
  std::copy(u_hat_.begin(), u_hat_.end(), spectrum.begin());
  padded_.inverse();
  double u4 = 0;
  for (const double v : padded_.values()) u4 += v * v * v * v;
  u4 /= double(padded_.size());
  return p_.length * (p_.eps * u2 / 2 + u4 / 4 + ux2 / 2 + j2 / 2);
}

double NormalFormSolver::dissipation() const {
  double jx2 = 0;
  for (std::size_t n = 1; n < w_hat_.size(); ++n) {
    const double k = p_.wavenumber(n);
    jx2 += 2 * k * k * std::norm(w_hat_[n]);
  }
  return p_.nu * p_.length * jx2;
}

}  // namespace shaker::continuum
