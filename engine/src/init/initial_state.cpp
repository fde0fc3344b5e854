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

// Whether a site's x lies in the nucleus's band.
bool in_band(double x, const Box& box, const Nucleus& nucleus) {
  return std::abs(x - 0.5 * box.lx) < 0.5 * nucleus.width;
}

double site_x(const Lattice& l, std::uint32_t site) {
  const int row = int(site) / l.columns, col = int(site) % l.columns;
  return (col + 0.5 * (row % 2)) * l.dx;
}

// How many of the lattice's sites lie in the band.
std::size_t band_sites(const Lattice& l, const Box& box, const Nucleus& nucleus) {
  std::size_t count = 0;
  for (std::uint32_t s = 0; s < l.sites(); ++s) count += in_band(site_x(l, s), box, nucleus);
  return count;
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
  // The band's share of the disks: density ratio r over a width w of lx.
  const Nucleus& nucleus = spec.nucleus;
  const bool planted = nucleus.width > 0;
  const double w = std::min(nucleus.width, box.lx), r = nucleus.density;
  const auto in_nucleus =
      planted ? std::size_t(std::llround(double(spec.n) * r * w / (r * w + box.lx - w))) : std::size_t(0);
  const std::size_t outside = spec.n - in_nucleus;
  // Widest spacing whose lattice has room for n disks (each part's, with a nucleus).
  const auto fits = [&](const Lattice& l) {
    if (!planted) return l.sites() >= spec.n;
    const std::size_t band = band_sites(l, box, nucleus);
    return band >= in_nucleus && l.sites() - band >= outside;
  };
  double lo = 1, hi = std::max(box.lx, box.ly) + 1;
  if (!fits(lattice_with_spacing(lo, box)))
    throw std::invalid_argument("cannot place " + std::to_string(spec.n) + " disks in the box");
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fits(lattice_with_spacing(mid, box)) ? lo : hi) = mid;
  }
  const Lattice lat = lattice_with_spacing(lo, box);
  const CounterRng rng{spec.seed};

  // Choose n of the sites by sorting them on a random key (pure function of the seed);
  // with a nucleus, the first of the band's and the first of the rest's.
  std::vector<std::uint32_t> sites(lat.sites());
  std::iota(sites.begin(), sites.end(), 0);
  std::vector<double> key(sites.size());
  for (std::uint32_t s = 0; s < sites.size(); ++s) key[s] = rng.uniform(RandomStream::initial_positions, s, 0);
  std::sort(sites.begin(), sites.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  if (planted) {
    std::vector<std::uint32_t> chosen;
    std::size_t band = 0, rest = 0;
    for (const std::uint32_t s : sites) {
      const bool inside = in_band(site_x(lat, s), box, nucleus);
      if (inside ? band < in_nucleus : rest < outside) chosen.push_back(s), ++(inside ? band : rest);
    }
    sites = std::move(chosen);
  }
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
