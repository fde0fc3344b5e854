// The restitution calibration at the corners of its range (--q from 0 to the largest
// accepted, --steps-per-contact from 3 to the largest accepted): every accepted pair
// loses exactly the requested energy per collision, none heats, the refused ones say which
// flag to change, and the specs that used to make the calibration loop forever return.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

struct Outcome {
  bool accepted = false;
  Calibration calibration;
  std::string message;
  double seconds = 0;
};

Outcome try_calibrate(const ContactSpec& spec) {
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  try {
    o.calibration = calibrate(spec);
    o.accepted = true;
  } catch (const std::invalid_argument& e) {
    o.message = e.what();
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("every accepted (q, steps per contact) corner loses 1 - alpha^2 per collision; the others are refused") {
  const std::vector<double> spcs = {3, 4, 5, 10, 20, 50, 100, 1000, max_steps_per_contact};
  std::printf("\n%8s %-13s %-8s %15s %13s %13s %10s %10s %9s %8s\n", "t_c/dt", "q", "outcome", "<e>", "1-<e^2>",
              "1-alpha^2", "rel diff", "var/loss", "seconds", "warning");
  int accepted = 0, refused = 0;
  for (const double spc : spcs) {
    const double lowest = lowest_restitution(spc);
    // The largest accepted q, and one just past it.
    const double q_max = (1 - lowest * (1 + 1e-9)) / 2, q_past = (1 - lowest * (1 - 1e-6)) / 2;
    for (const double q : {0.0, 1e-7, 1e-5, 1e-4, 0.02, 0.1, 0.3, 0.45, q_max, q_past}) {
      const double alpha = 1 - 2 * q, target = 1 - alpha * alpha;
      const ContactSpec spec{alpha, 0.02, spc};
      const Outcome o = try_calibrate(spec);
      INFO("t_c/dt " << spc << " q " << q << " alpha " << alpha << " lowest " << lowest << " message " << o.message);
      // Refused exactly below the lowest restitution (q_max is accepted, q_past is not).
      CHECK(o.accepted == (alpha >= lowest));
      if (!o.accepted) {
        ++refused;
        std::printf("%8.0f %-13.9g %-8s %s\n", spc, q, "refused", o.message.c_str());
        CHECK(contains(o.message, "--q"));
        CHECK(contains(o.message, "--steps-per-contact"));
        CHECK(contains(o.message, "lowest restitution"));
        continue;
      }
      ++accepted;
      const Calibration& c = o.calibration;
      const PhaseStatistics& s = c.restitution;
      const double loss = 1 - s.mean_square;
      const double rel = target > 0 ? loss / target - 1 : loss;
      std::printf("%8.0f %-13.9g %-8s %15.12f %13.6e %13.6e %10.2e %10.2e %9.4f %8s\n", spc, q, "accepted", s.mean,
                  loss, target, rel, c.spread_fraction, o.seconds, c.warning ? "yes" : "");
      if (q > 0) {
        CHECK(loss > 0);  // never net heating
        // Relative to the loss: the phase average's round-off, ~1e-16 over ~t_c/dt steps,
        // against a loss of 4e-7 at q = 1e-7.
        CHECK(std::abs(rel) < 1e-7);
      } else {
        CHECK(std::abs(loss) < 1e-10);
        CHECK(s.mean_square <= 1 + 1e-12);
      }
      CHECK(c.law.damping >= 0);
      CHECK(step_map_spectral_radius(c.law, spec.time_step(), 3) <= 1 + 1e-12);
      CHECK(c.spread_fraction == doctest::Approx(target > 0 ? s.variance() / target : 0));
      CHECK(c.warning.has_value() == (c.spread_fraction > spread_warning_fraction));
      if (c.warning) {
        CHECK(contains(*c.warning, "--steps-per-contact"));
        CHECK(contains(*c.warning, "var(e)"));
      }
      // An independent look at the calibrated law: the engine's own stepping at a few
      // phases brackets the exact average.
      const int phases = spc >= 1000 ? 8 : 256;
      const PhaseStatistics sampled = discrete_restitution_over_phases(c.law, spec.time_step(), phases);
      CHECK(sampled.min >= s.min - 1e-12);
      CHECK(sampled.max <= s.max + 1e-12);
      CHECK(std::abs(sampled.mean_square - s.mean_square) <= s.spread() * (s.max + s.min) + 1e-12);
    }
  }
  std::printf("%d accepted, %d refused\n", accepted, refused);
  // Refused past the stated bound on --steps-per-contact.
  const Outcome beyond = try_calibrate({0.96, 0.02, max_steps_per_contact * 1.01});
  CHECK_FALSE(beyond.accepted);
  CHECK(contains(beyond.message, "--steps-per-contact"));
}

TEST_CASE("the elastic gas at 4 steps per contact no longer gains energy per collision") {
  // Undamped, the scheme returns <e> = 1.0005 at 4 steps per contact: the q = 0 gas heats.
  const ContactSpec spec{1, 0.02, 4};
  const double dt = spec.time_step();
  const PhaseStatistics undamped = phase_averaged_restitution(continuous_time_law(1, spec.contact_time), dt);
  const Calibration c = calibrate(spec);
  std::printf("q = 0, t_c/dt = 4: undamped <e> %.7f <e^2> %.7f; calibrated gamma %.4g: <e> %.7f <e^2> %.15f\n",
              undamped.mean, undamped.mean_square, c.law.damping, c.restitution.mean, c.restitution.mean_square);
  CHECK(undamped.mean_square > 1 + 1e-3);
  CHECK(c.law.damping > 0);
  CHECK(c.restitution.mean_square <= 1 + 1e-12);
  CHECK(c.restitution.mean_square >= 1 - 1e-12);
  // Where the undamped scheme does not gain, no damping is added.
  const Calibration fine = calibrate({1, 0.02, 1000});
  std::printf("q = 0, t_c/dt = 1000: gamma %g, 1 - <e^2> = %.3e\n", fine.law.damping, 1 - fine.restitution.mean_square);
  CHECK(fine.law.damping == 0);
  CHECK(std::abs(1 - fine.restitution.mean_square) < 1e-12);
}

TEST_CASE("an elastic gas in the engine at 4 steps per contact keeps its energy; undamped it heats") {
  // 400 disks at area fraction 0.31 in a periodic box, ~5e4 collisions per run. Undamped,
  // each collision gains 1.4e-3 of its normal kinetic energy on average, +25% of the
  // energy by t = 100; calibrated, the mean gain is zero and what is left is the random
  // walk of the +-3% spread per collision, ~3% of the energy per run, so three seeds.
  auto energy_change = [](const LinearSpringDashpot& law, std::uint64_t seed) {
    const SmallScene scene{.n = 400, .lx = 32, .ly = 32, .restitution = 1, .contact_time = 0.02,
                           .steps_per_contact = 4, .seed = seed};
    const DemSettings settings = scene.settings(true);
    PeriodicBox box(settings, law, scene.initial(true));
    auto energy = [&] { return kinetic_energy(box) + box.potential_energy(); };
    const double e0 = energy();
    box.run(static_cast<std::uint64_t>(100 / settings.dt));
    CHECK(box.ledger().pairs.contacts_begun > 40000);
    return (energy() - e0) / e0;
  };
  const ContactSpec spec{1, 0.02, 4};
  double calibrated = 0, undamped = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    const double c = energy_change(calibrated_law(spec), seed);
    const double u = energy_change(continuous_time_law(1, spec.contact_time), seed);
    std::printf("q = 0, t_c/dt = 4, seed %llu, t = 100: dE/E calibrated %+.4f, undamped %+.4f\n",
                (unsigned long long)seed, c, u);
    calibrated += c / 3;
    undamped += u / 3;
  }
  std::printf("mean over seeds: calibrated %+.4f, undamped %+.4f\n", calibrated, undamped);
  CHECK(std::abs(calibrated) < 0.06);
  CHECK(undamped > 0.15);
  CHECK(undamped > 4 * std::abs(calibrated));
}

TEST_CASE("a restitution the scheme cannot reach is refused promptly, where the calibration used to loop forever") {
  // q = 0.48 at 20 steps per contact: doubling gamma skipped past the dip of the
  // restitution at gamma dt / mu = 1 and went on doubling. Now it just has to return.
  std::string message;
  try {
    calibrated_law({1 - 2 * 0.48, 0.02, 20});
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  std::printf("q = 0.48, t_c/dt = 20: %s\n", message.c_str());
  CHECK(contains(message, "--q 0.48 (restitution 0.04) is below the lowest restitution 0.05772"));
  CHECK(contains(message, "--steps-per-contact 20"));
  CHECK(contains(message, "lower --q to at most 0.47114"));
  // The figure it quotes is accepted as given.
  CHECK_NOTHROW(calibrated_law({1 - 2 * 0.47114, 0.02, 20}));
  // The same at many steps per contact, where the old search was slowest.
  CHECK_THROWS_AS(calibrated_law({1e-12, 0.02, 1000}), std::invalid_argument);
}

TEST_CASE("the warning on the phase spread: reachable by the caller, with its figure") {
  // q = 1e-7 at 10 steps per contact: a mean-restitution calibration heated this gas;
  // matching <e^2> keeps the loss, but var(e) is 3.3 times the loss itself.
  const auto warning = calibration_warning({1 - 2e-7, 0.02, 10});
  REQUIRE(warning.has_value());
  std::printf("%s\n", warning->c_str());
  CHECK(contains(*warning, "--q 1e-07 at --steps-per-contact 10"));
  CHECK(contains(*warning, "330% of the energy loss"));
  CHECK(warning->find('\n') == std::string::npos);
  // The default scene (q = 0.02, 20 steps per contact) is far inside the 1% rule.
  const Calibration c = calibrate({0.96, 0.02, 20});
  std::printf("q = 0.02, t_c/dt = 20: var(e) / (1 - alpha^2) = %.2e\n", c.spread_fraction);
  CHECK_FALSE(c.warning.has_value());
  CHECK(c.spread_fraction < 1e-4);
  // What a mean-restitution calibration misses is var(e): at 4 steps and q = 1e-4 it would
  // have kept only a tenth of the loss; here the loss is matched and the figure reports it.
  const Calibration coarse = calibrate({1 - 2e-4, 0.02, 4});
  CHECK(coarse.spread_fraction == doctest::Approx(0.9).epsilon(0.05));
}
