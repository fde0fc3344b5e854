// The phase observer on synthetic gases (observe/phase_observer.hpp): a homogeneous gas
// with Poisson noise holds one phase and no bubble however long it is watched; a gas that
// opens a dilute gap has a bubble once the gap has lasted the persistence time, born when
// it opened, at the densities of the gap and of the rest; a checkpoint taken half way and
// loaded into a new observer continues to the same results. Gases drawn from a density
// profile rho(x, t): light streaks of the fluctuating gas moving through it never count
// as bubbles; two gaps that grow into each other are two bubbles, then one; a dense
// region that forms in a dilute gas is one dense region at its density; a growing bubble's
// densification fronts are read at their speed and its ringing size at its period and
// damping; a bubble falling with the gas of a tilted table is found in the gas's frame.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/observer.hpp"
#include "shaker/observe/phase_observer.hpp"

using namespace shaker;
namespace fs = std::filesystem;

static_assert(Observer<PhaseObserver>);

namespace {

struct Gas {
  Box box{1000, 20, false};
  Particles particles;
  std::vector<double> vx, vy;
  Ledger ledger;

  // N disks: uniform in x, except that for t >= gap_from the interval [400, 600) holds
  // them at a quarter of the density of the rest. Fresh positions at every sample.
  void place(double t, double gap_from, std::uint64_t seed) {
    const std::size_t n = 4000;  // n0 = 0.2
    particles.resize(n);
    vx.assign(n, 0.0), vy.assign(n, 0.0);
    std::mt19937_64 gen(seed * 1000003 + std::uint64_t(t));
    std::uniform_real_distribution<double> u(0, 1);
    const bool gap = t >= gap_from;
    // Densities d (gap) and 4d (rest) with 200 d + 800 x 4 d = n / ly.
    const double share_gap = gap ? 200.0 / (200.0 + 800.0 * 4) : 0.2;
    for (std::size_t i = 0; i < n; ++i) {
      const bool in_gap = u(gen) < share_gap;
      double x = in_gap ? 400 + 200 * u(gen) : 800 * u(gen);
      if (!in_gap && x >= 400) x += 200;
      particles.x[i] = x;
      particles.y[i] = box.ly * u(gen);
    }
    ledger.time = t;
  }
  SampleView view() const { return {particles, vx, vy, box, ledger, true}; }
};

// N disks drawn from the density profile rho(x, t) (any scale; rho <= rho_max) by
// rejection, fresh at every sample, in a box of 2000 x 20.
struct ProfileGas {
  Box box{2000, 20, false};
  std::function<double(double, double)> rho;
  double rho_max = 1;
  std::size_t n = 6000;
  Particles particles;
  std::vector<double> vx, vy;
  Ledger ledger;

  void place(double t, std::uint64_t seed) {
    particles.resize(n);
    vx.assign(n, 0.0), vy.assign(n, 0.0);
    std::mt19937_64 gen(seed * 1000003 + std::uint64_t(t));
    std::uniform_real_distribution<double> u(0, 1);
    // The profile at t, tabulated every half diameter (finer than any bin).
    std::vector<double> table(std::size_t(2 * box.lx));
    for (std::size_t k = 0; k < table.size(); ++k) table[k] = rho((k + 0.5) / 2, t);
    for (std::size_t i = 0; i < n; ++i) {
      double x;
      do x = box.lx * u(gen);
      while (u(gen) * rho_max > table[std::min(table.size() - 1, std::size_t(2 * x))]);
      particles.x[i] = x;
      particles.y[i] = box.ly * u(gen);
    }
    ledger.time = t;
  }
  SampleView view() const { return {particles, vx, vy, box, ledger, true}; }
};

// Samples every 10 time units over [0, t_end] and returns the summary.
Summary watch_profile(PhaseObserver& observer, ProfileGas& gas, double t_end, std::uint64_t seed, RunOutput& out) {
  for (double t = 0; t <= t_end; t += 10) {
    gas.place(t, seed);
    observer.sample(gas.view(), out);
  }
  Summary s;
  observer.summarize(gas.view(), s);
  return s;
}

PhaseSettings settings() {
  return {.bin_width = 10, .smooth_x = 30, .smooth_t = 50, .split_window = 500, .persistence = 300,
          .min_width = 40, .threshold = std::nullopt};
}

// Samples `observer` every 10 time units over [from, to] of a gas whose gap opens at
// `gap_from`.
void watch(PhaseObserver& observer, Gas& gas, double from, double to, double gap_from, std::uint64_t seed,
           RunOutput& out) {
  for (double t = from; t <= to; t += 10) {
    gas.place(t, gap_from, seed);
    observer.sample(gas.view(), out);
  }
}

double summary_number(const Summary& s, const std::string& name) {
  for (const auto& e : s.entries)
    if (e.name == name) return e.is_text ? std::nan("") : e.number;
  FAIL("no summary line " << name);
  return 0;
}

struct TempFile {
  fs::path path = fs::temp_directory_path() / ("shaker_phase_observer_" + std::to_string(::getpid()));
  TempFile() { fs::create_directories(path); }
  ~TempFile() { fs::remove_all(path); }
};

}  // namespace

TEST_CASE("a homogeneous gas has one phase and no bubble; a lasting gap is one bubble from when it opened") {
  TempFile dir;
  RunOutput out((dir.path / "run.h5").string(), "test");
  Gas gas;
  PhaseObserver homogeneous(settings());
  watch(homogeneous, gas, 0, 3000, 1e300, 1, out);
  Summary none;
  homogeneous.summarize(gas.view(), none);
  CHECK(summary_number(none, "bubbles") == 0);
  CHECK(std::isnan(summary_number(none, "nucleation time")));  // text: none
  const std::vector<double> separation = h5::read_doubles(out.file(), "/phases/separation");
  std::size_t two_phase_samples = 0;
  double largest = 0;
  for (const double d : separation) two_phase_samples += d > 2, largest = std::max(largest, d);
  MESSAGE("homogeneous gas: Ashman's D at most " << largest << ", above 2 in " << two_phase_samples << " of "
                                                 << separation.size() << " samples, "
                                                 << homogeneous.tracker().tracks().size() << " passing regions");
  for (const auto& t : homogeneous.tracker().tracks()) CHECK(!t.confirmed);

  RunOutput out2((dir.path / "run2.h5").string(), "test");
  PhaseObserver opening(settings());
  watch(opening, gas, 0, 3000, 1000, 2, out2);
  Summary found;
  opening.summarize(gas.view(), found);
  MESSAGE("nucleation time " << summary_number(found, "nucleation time") << ", bubble density "
                             << summary_number(found, "bubble density") << ", dense density "
                             << summary_number(found, "dense density"));
  CHECK(summary_number(found, "bubbles") == 1);
  // Born within a few smoothing times of the gap's opening at t = 1000.
  CHECK(summary_number(found, "nucleation time") >= 1000);
  CHECK(summary_number(found, "nucleation time") <= 1000 + 4 * 50);
  const double d = 4000.0 / 20 / (200 + 800 * 4.0);  // the gap's density
  // Within 5% (relative) of the gap's and the rest's densities.
  CHECK(std::abs(summary_number(found, "bubble density") / d - 1) < 0.05);
  CHECK(std::abs(summary_number(found, "dense density") / (4 * d) - 1) < 0.05);
  // The gap stays as it is: its edges stand still, to within a bin over the window.
  CHECK(std::abs(summary_number(found, "bubble edge speed")) < 10.0 / 500);
  // The rest of the gas is uniform: no layer piles up, no front runs, nothing rings.
  MESSAGE("front speed " << summary_number(found, "front speed") << ", size oscillation period "
                         << summary_number(found, "size oscillation period"));
  CHECK(std::isnan(summary_number(found, "front speed")));
  CHECK(std::isnan(summary_number(found, "size oscillation period")));
}

TEST_CASE("a checkpoint half way continues to the same results") {
  TempFile dir;
  RunOutput out((dir.path / "run.h5").string(), "test");
  Gas gas;
  PhaseObserver straight(settings()), first(settings());
  double t = 0;
  for (; t <= 1500; t += 10) {
    gas.place(t, 1000, 3);
    straight.sample(gas.view(), out);
    first.sample(gas.view(), out);
  }
  const std::string path = (dir.path / "checkpoint.h5").string();
  {
    h5::File f = h5::File::create(path);
    h5::Handle g = h5::group(f.id(), "/observers/phases");
    first.save(g.get());
  }
  PhaseObserver resumed(settings());
  {
    const h5::File f = h5::File::open_read(path);
    h5::Handle g = h5::open_group(f.id(), "/observers/phases");
    resumed.load(g.get(), out);
  }
  for (; t <= 3000; t += 10) {
    gas.place(t, 1000, 3);
    straight.sample(gas.view(), out);
    resumed.sample(gas.view(), out);
  }
  Summary a, b;
  straight.summarize(gas.view(), a);
  resumed.summarize(gas.view(), b);
  REQUIRE(a.entries.size() == b.entries.size());
  for (std::size_t k = 0; k < a.entries.size(); ++k) {
    CHECK(a.entries[k].name == b.entries[k].name);
    CHECK(a.entries[k].text == b.entries[k].text);
    if (!std::isnan(a.entries[k].number)) CHECK(a.entries[k].number == b.entries[k].number);
  }
  REQUIRE(straight.tracker().tracks().size() == resumed.tracker().tracks().size());
  for (std::size_t k = 0; k < straight.tracker().tracks().size(); ++k)
    CHECK(straight.tracker().tracks()[k].left == resumed.tracker().tracks()[k].left);
}

TEST_CASE("light streaks moving through the gas are not bubbles") {
  // The fluctuating gas of the paper's box: density streaks a few hundred diameters apart
  // with a spread of about 0.04 on n0 = 0.15 (27%), drifting. A sum of 24 modes of
  // wavelengths 150 to 600 with random phases, each drifting at its own speed (0.2 to 0.5
  // diameters per time unit either way), so that light patches form, deepen and pass.
  TempFile dir;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    RunOutput out((dir.path / ("streaks" + std::to_string(seed) + ".h5")).string(), "test");
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> u(0, 1);
    struct Mode {
      double k, phase, speed;
    };
    std::vector<Mode> modes;
    const std::size_t count = 24;
    for (std::size_t m = 0; m < count; ++m)
      modes.push_back({2 * M_PI / (150 + 450 * u(gen)), 2 * M_PI * u(gen), (u(gen) < 0.5 ? -1 : 1) * (0.2 + 0.3 * u(gen))});
    const double amplitude = 0.27 * std::sqrt(2.0 / count);  // the sum's relative spread 0.27
    ProfileGas gas;
    gas.rho = [&](double x, double t) {
      double r = 1;
      for (const Mode& m : modes) r += amplitude * std::sin(m.k * (x - m.speed * t) + m.phase);
      return std::max(r, 0.0);
    };
    gas.rho_max = 1 + amplitude * count;
    PhaseSettings streak_settings = settings();
    streak_settings.persistence = 1000, streak_settings.split_window = 2000;
    PhaseObserver observer(streak_settings);
    const Summary s = watch_profile(observer, gas, 4000, seed, out);
    std::size_t confirmed = 0;
    for (const auto& t : observer.tracker().tracks()) confirmed += t.confirmed;
    MESSAGE("seed " << seed << ": " << observer.tracker().tracks().size() << " passing regions, " << confirmed
                    << " confirmed");
    CHECK(confirmed == 0);
    CHECK(std::isnan(summary_number(s, "nucleation time")));
  }
}

TEST_CASE("two gaps that grow into each other are two bubbles, then one") {
  TempFile dir;
  RunOutput out((dir.path / "merge.h5").string(), "test");
  ProfileGas gas;
  // From t = 500 two gaps centred at 800 and 1200 at a quarter of the density, each
  // widening by 0.1 per time unit on either side: they touch at t = 500 + 200 / 0.1 -
  // 500 (half widths 100 at the start) = 2000.
  gas.rho = [](double x, double t) {
    if (t < 500) return 1.0;
    const double half = 50 + 0.1 * (t - 500);
    return std::abs(x - 800) < half || std::abs(x - 1200) < half ? 0.25 : 1.0;
  };
  PhaseObserver observer(settings());
  std::vector<double> bubbles_at;
  for (double t = 0; t <= 4000; t += 10) {
    gas.place(t, 5);
    observer.sample(gas.view(), out);
    if (t == 1500 || t == 3500) bubbles_at.push_back(observer.tracker().confirmed(true));
  }
  REQUIRE(bubbles_at.size() == 2);
  CHECK(bubbles_at[0] == 2);
  CHECK(bubbles_at[1] == 1);
}

TEST_CASE("a dense region forming in a dilute gas is one dense region at its density") {
  TempFile dir;
  RunOutput out((dir.path / "dense.h5").string(), "test");
  ProfileGas gas;
  gas.n = 3000;
  // A dilute gas; from t = 1000, [900, 1100) holds disks at five times its density.
  gas.rho = [](double x, double t) { return t >= 1000 && x >= 900 && x < 1100 ? 5.0 : 1.0; };
  gas.rho_max = 5;
  PhaseObserver observer(settings());
  const Summary s = watch_profile(observer, gas, 3000, 6, out);
  const double dilute = 3000.0 / 20 / (1800 + 200 * 5.0);  // the background's density
  MESSAGE("dense density " << summary_number(s, "dense density") << " (planted " << 5 * dilute << ")");
  CHECK(summary_number(s, "dense regions") == 1);
  // Nucleated when the dense region formed, within the split window (500): the window
  // must hold enough of the new phase's values for the two-Gaussian test.
  CHECK(summary_number(s, "nucleation time") >= 1000);
  CHECK(summary_number(s, "nucleation time") <= 1000 + 500);
  CHECK(std::abs(summary_number(s, "dense density") / (5 * dilute) - 1) < 0.05);
  CHECK(std::abs(summary_number(s, "bubble density") / dilute - 1) < 0.05);
}

TEST_CASE("a bubble's densification fronts run away at their speed; once they meet, its size rings down") {
  // A bubble born at t = 500 at x = 1000 whose half width grows by 0.05 per time unit,
  // the gas it pushes out piled up in a layer whose outer edge (the front) runs away from
  // the centre at 0.25; the two fronts meet across the seam at t = 500 + 970 / 0.25.
  // From then the half width rings about where it was: 40 sin(2 pi s / 600) e^{-s / 1500}.
  constexpr double born = 500, edge = 0.05, front = 0.25, meet = born + 970 / front;
  constexpr double period = 600, damping = 1500;
  const auto half_width = [&](double t) {
    if (t < meet) return 30 + edge * (t - born);
    const double s = t - meet;
    return 30 + edge * (meet - born) + 40 * std::sin(2 * M_PI * s / period) * std::exp(-s / damping);
  };
  ProfileGas gas;
  gas.rho_max = 2;
  // Relative densities: 0.2 in the bubble, 1 in the untouched gas, and in the layer what
  // the bubble lacks spread over the layer's width.
  gas.rho = [&](double x, double t) {
    if (t < born) return 1.0;
    const double d = std::abs(x - 1000), h = half_width(t);
    if (d < h) return 0.2;
    const double reach = t < meet ? 30 + front * (t - born) : 1000;
    if (d >= reach) return 1.0;
    return std::min(2.0, 1 + 0.8 * h / (reach - h));
  };
  TempFile dir;
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
  RunOutput out((dir.path / ("fronts" + std::to_string(seed) + ".h5")).string(), "test");
  PhaseObserver observer(settings());
  const Summary s = watch_profile(observer, gas, meet + 3000, seed, out);
  std::size_t late_fronts = 0;
  for (const auto& t : observer.tracker().tracks())
    if (t.dilute && t.confirmed)
      for (std::size_t i = 0; i < t.times.size(); ++i)
        late_fronts += t.times[i] > meet + 200 && (std::isfinite(t.front_left[i]) || std::isfinite(t.front_right[i]));
  MESSAGE("front speed " << summary_number(s, "front speed") << ", bubble edge speed "
                         << summary_number(s, "bubble edge speed") << ", size oscillation period "
                         << summary_number(s, "size oscillation period") << ", damping time "
                         << summary_number(s, "size oscillation damping time") << "; fronts after they met in "
                         << late_fronts << " rows");
  CHECK(summary_number(s, "bubbles") == 1);
  CHECK(std::abs(summary_number(s, "front speed") / front - 1) < 0.1);
  CHECK(std::abs(summary_number(s, "size oscillation period") / period - 1) < 0.1);
  CHECK(std::abs(summary_number(s, "size oscillation damping time") / damping - 1) < 0.3);
  }
}

TEST_CASE("on a table tilted along x the gas falls, and its bubble is found in the gas's frame") {
  // A gap at a quarter of the density, opening at t = 500 and falling with the whole gas
  // as x = g t^2 / 2 (g = 1e-3: 3 diameters per time unit by t = 3000, past a region's
  // width between samples). The disks carry the gas's velocity g t.
  constexpr double g = 1e-3;
  TempFile dir;
  for (const bool velocities : {true, false}) {
    RunOutput out((dir.path / (velocities ? "falling.h5" : "blind.h5")).string(), "test");
    ProfileGas gas;
    gas.rho = [&](double x, double t) {
      const double in_gas = std::fmod(std::fmod(x - 0.5 * g * t * t, 2000) + 2000, 2000);
      return t >= 500 && in_gas >= 900 && in_gas < 1100 ? 0.25 : 1.0;
    };
    PhaseObserver observer(settings());
    for (double t = 0; t <= 3000; t += 10) {
      gas.place(t, 11);
      if (velocities) gas.vx.assign(gas.n, g * t);
      observer.sample(gas.view(), out);
    }
    Summary s;
    observer.summarize(s);
    MESSAGE(std::string(velocities ? "following the flow: " : "in the table's frame: ")
            << summary_number(s, "bubbles") << " bubbles, born at " << summary_number(s, "nucleation time"));
    if (velocities) {
      CHECK(summary_number(s, "bubbles") == 1);
      CHECK(summary_number(s, "nucleation time") >= 500);
      CHECK(summary_number(s, "nucleation time") <= 500 + 500);  // within the split window
      const double d = 6000.0 / 20 / (200 * 0.25 + 1800);  // the gap's density
      CHECK(std::abs(summary_number(s, "bubble density") / (0.25 * d) - 1) < 0.05);
    } else {
      CHECK(summary_number(s, "bubbles") == 0);  // it drifts past: no bubble stands
    }
  }
}
