#include "shaker/continuum/normal_form_stability.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaker/continuum/etd_propagator.hpp"
#include "shaker/continuum/normal_form.hpp"
#include "shaker/continuum/normal_form_diagnostics.hpp"
#include "shaker/continuum/normal_form_initial.hpp"

namespace shaker::continuum {

const char* name(Stability s) {
  switch (s) {
    case Stability::stable: return "stable";
    case Stability::metastable: return "metastable";
    case Stability::unstable: return "unstable";
  }
  return "?";
}

Stability predicted_stability(double eps, double mean) {
  const double u2 = mean * mean;
  if (eps >= 0 || u2 >= -eps) return Stability::stable;
  return 3 * u2 < -eps ? Stability::unstable : Stability::metastable;
}

namespace {

struct RunEnd {
  std::size_t bubbles = 0;
  FieldRange range;
  double dt = 0;
};

// The step a run from `u0` takes: p.dt, or half the stability limit where p.dt is beyond it.
double run_time_step(const NormalFormParameters& p, const std::vector<double>& u0) {
  const double amplitude = checked_amplitude(p, u0);
  if (check_stability(p, etd2_propagators(p), amplitude).stable) return p.dt;
  return 0.5 * stable_time_step_limit(p, amplitude);
}

// The probe's two starts: small noise about `mean`, and the same with the nucleus.
std::pair<InitialProfile, InitialProfile> probe_profiles(const NormalFormParameters& p, double mean,
                                                         const StabilityProbe& probe) {
  if (!(p.eps != 0 && std::isfinite(p.eps)))
    throw std::invalid_argument("eps " + std::to_string(p.eps) + ": a probe needs eps != 0");
  const double phase = std::sqrt(std::abs(p.eps));
  InitialProfile noisy{.mean = mean, .noise = probe.noise, .seed = probe.seed};
  InitialProfile nucleated = noisy;
  nucleated.depth = (mean >= 0 ? 1 : -1) * (std::abs(mean) + phase);
  nucleated.width = probe.nucleus_lengths / phase;
  return {noisy, nucleated};
}

RunEnd run(NormalFormParameters p, const InitialProfile& profile, double t_end) {
  const std::vector<double> u0 = initial_u(p, profile), j0(p.points, 0.0);
  p.dt = run_time_step(p, u0);
  NormalFormSolver solver(p, u0, j0);
  solver.advance(static_cast<std::uint64_t>(std::ceil(t_end / p.dt - 1e-9)));
  const std::vector<double> u = solver.u();
  return {count_bubbles(u, profile.mean, p.eps), field_range(u), p.dt};
}

}  // namespace

double probe_time_step(const NormalFormParameters& p, double mean, const StabilityProbe& probe) {
  const auto [noisy, nucleated] = probe_profiles(p, mean, probe);
  return std::min(run_time_step(p, initial_u(p, noisy)), run_time_step(p, initial_u(p, nucleated)));
}

ProbeResult probe_stability(const NormalFormParameters& p, double mean, const StabilityProbe& probe) {
  const auto [noisy, nucleated] = probe_profiles(p, mean, probe);
  ProbeResult r;
  const RunEnd a = run(p, noisy, probe.t_end);
  const RunEnd b = run(p, nucleated, probe.t_end);
  r.bubbles_from_noise = a.bubbles;
  r.bubbles_from_nucleus = b.bubbles;
  r.u_min_noise = a.range.min;
  r.u_max_noise = a.range.max;
  r.dt = std::min(a.dt, b.dt);
  r.stability = a.bubbles > 0 ? Stability::unstable : b.bubbles > 0 ? Stability::metastable : Stability::stable;
  return r;
}

}  // namespace shaker::continuum
