// The phase observer on synthetic gases (observe/phase_observer.hpp): a homogeneous gas
// with Poisson noise holds one phase and no bubble however long it is watched; a gas that
// opens a dilute gap has a bubble once the gap has lasted the persistence time, born when
// it opened, at the densities of the gap and of the rest; a checkpoint taken half way and
// loaded into a new observer continues to the same results.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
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
