#include "shaker/init/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "shaker/util/counter_rng.hpp"

namespace shaker {

namespace {

struct Lattice {
  int columns = 0, rows = 0;
  double dx = 0, dy = 0, y0 = 0;
  std::size_t sites() const { return static_cast<std::size_t>(columns) * rows; }
  // Room each disk has around its site without reaching a neighbor's room.
  double room() const { return std::min(dx, std::hypot(0.5 * dx, dy)) - 1; }
};

Lattice lattice_with_spacing(double a, const Box& box) {
  Lattice l;
  l.columns = static_cast<int>(box.lx / a);
  l.dx = l.columns > 0 ? box.lx / l.columns : 0;
  const double row = a * std::sqrt(3.0) / 2;
  if (box.periodic_y) {
    l.rows = static_cast<int>(box.ly / row);
    // An odd row count breaks the stagger across the periodic boundary.
    if (l.rows % 2) --l.rows;
    l.dy = l.rows > 0 ? box.ly / l.rows : 0;
    l.y0 = 0.5 * l.dy;
  } else {
    const double span = box.ly - 1;  // centres stay at least 1/2 from each wall
    l.rows = span >= 0 ? static_cast<int>(span / row) + 1 : 0;
    l.dy = l.rows > 1 ? span / (l.rows - 1) : 0;
    l.y0 = 0.5;
  }
  return l;
}

}  // namespace

Particles initial_state(const InitialStateSpec& spec, const Box& box) {
  const double phi = M_PI / 4 * spec.n / box.area();
  if (phi > max_area_fraction) {
    std::ostringstream m;
    m << "area fraction " << phi << " (n = " << spec.n << " in " << box.lx << " x " << box.ly
      << ") is above " << max_area_fraction << " and cannot be packed";
    throw std::invalid_argument(m.str());
  }
  // Widest spacing whose lattice has room for n disks.
  double lo = 1, hi = std::max(box.lx, box.ly) + 1;
  if (lattice_with_spacing(lo, box).sites() < spec.n)
    throw std::invalid_argument("cannot place " + std::to_string(spec.n) + " disks in the box");
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (lattice_with_spacing(mid, box).sites() >= spec.n ? lo : hi) = mid;
  }
  const Lattice lat = lattice_with_spacing(lo, box);
  const CounterRng rng{spec.seed};

  // Choose n of the sites by sorting them on a random key (pure function of the seed).
  std::vector<std::uint32_t> sites(lat.sites());
  std::iota(sites.begin(), sites.end(), 0);
  std::vector<double> key(sites.size());
  for (std::uint32_t s = 0; s < sites.size(); ++s) key[s] = rng.uniform(RandomStream::initial_positions, s, 0);
  std::sort(sites.begin(), sites.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  sites.resize(spec.n);
  std::sort(sites.begin(), sites.end());

  Particles p;
  p.resize(spec.n);
  const double jitter = std::max(0.0, 0.5 * lat.room()) * (1 - 1e-9);
  const double sd = std::sqrt(spec.temperature);
  double px = 0, py = 0;
  for (std::uint32_t i = 0; i < spec.n; ++i) {
    const int row = sites[i] / lat.columns, col = sites[i] % lat.columns;
    const auto [u1, u2] = rng.uniform_pair(RandomStream::initial_positions, i, 1);
    const double r = jitter * std::sqrt(u1), theta = 2 * M_PI * u2;
    double x = (col + 0.5 * (row % 2)) * lat.dx + r * std::cos(theta);
    double y = lat.y0 + row * lat.dy + r * std::sin(theta);
    if (!box.periodic_y) y = std::clamp(y, 0.5, box.ly - 0.5);
    p.x[i] = box.wrap_x(x);
    p.y[i] = box.wrap_y(y);
    // Box-Muller.
    const auto [w1, w2] = rng.uniform_pair(RandomStream::initial_velocities, i, 0);
    const double rho = sd * std::sqrt(-2 * std::log(w1));
    p.vx[i] = rho * std::cos(2 * M_PI * w2);
    p.vy[i] = rho * std::sin(2 * M_PI * w2);
    px += p.vx[i];
    py += p.vy[i];
  }
  // Zero total momentum along every periodic axis: P_x always, P_y when no wall takes
  // it up (otherwise the whole gas drifts).
  for (auto& v : p.vx) v -= px / spec.n;
  if (box.periodic_y)
    for (auto& v : p.vy) v -= py / spec.n;
  return p;
}

}  // namespace shaker
