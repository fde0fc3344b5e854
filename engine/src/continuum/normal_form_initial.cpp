#include "shaker/continuum/normal_form_initial.hpp"

#include <cmath>

#include "shaker/util/counter_rng.hpp"

namespace shaker::continuum {

std::vector<double> initial_u(const NormalFormParameters& p, const InitialProfile& profile) {
  const std::size_t n = p.points;
  std::vector<double> delta(n, 0.0);
  const CounterRng rng{profile.seed};
  for (std::size_t m = 0; m < n; ++m) {
    double d = 0;
    if (profile.noise > 0)
      d += profile.noise * (2 * rng.uniform(RandomStream::normal_form_noise, 0, m) - 1);
    if (profile.width > 0) {
      const double x = double(m) * p.dx();
      double dist = std::abs(x - p.length / 2);
      dist = std::min(dist, p.length - dist);
      d -= profile.depth * std::exp(-dist * dist / (2 * profile.width * profile.width));
    }
    delta[m] = d;
  }
  double sum = 0;
  for (const double d : delta) sum += d;
  const double shift = sum / double(n);
  std::vector<double> u(n);
  for (std::size_t m = 0; m < n; ++m) u[m] = profile.mean + (delta[m] - shift);
  return u;
}

}  // namespace shaker::continuum
