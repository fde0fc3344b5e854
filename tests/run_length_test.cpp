// Where advance_to(t) leaves the time-stepped engine (the run loop's one way to move it):
// the first step at or after t, so every accepted t_end ends, at most one step late; t on
// a grid of multiples of dt (with the division's round-off) lands on its own step.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

TEST_CASE("advance_to ends at the first step at or after t, for any t and dt") {
  std::size_t cases = 0;
  for (const double contact_time : {0.02, 0.03, 0.013})
    for (const double steps_per_contact : {20.0, 7.0, 3.3}) {
      SmallScene scene;
      scene.n = 20;
      scene.lx = 12;
      scene.ly = 12;
      scene.contact_time = contact_time;
      scene.steps_per_contact = steps_per_contact;
      const double dt = contact_time / steps_per_contact;
      std::vector<double> targets = {1e-12, 1e-5, 0.5 * dt, dt, 1.0004, 2, 2 + 1e-9, 10.0 / 3, 7 * dt, 7 * dt + 1e-7 * dt};
      for (int k = 1; k <= 40; ++k) targets.push_back(k * 0.05);  // a sampling grid not aligned with dt
      auto engine = scene.elastic_box();
      for (const double t : targets) {
        if (t < engine.time()) continue;
        engine.advance_to(t);
        const double steps = static_cast<double>(engine.steps());
        INFO("dt " << dt << " t " << t << " steps " << steps << " time " << engine.time());
        CHECK(engine.time() == steps * dt);
        CHECK(steps * dt >= t - 1e-6 * dt);          // at or after t (a hair's round-off allowed)
        CHECK((steps - 1) * dt < t - 1e-6 * dt + 1e-15);  // and the first such step
        ++cases;
      }
      // A grid time that is a whole number of steps lands on exactly that step.
      auto fresh = scene.elastic_box();
      fresh.advance_to(7 * dt);
      CHECK(fresh.steps() == 7);
    }
  std::printf("advance_to: %zu targets over 9 time steps end at their first step at or after t\n", cases);
}

TEST_CASE("advance_to refuses a time it cannot reach") {
  SmallScene scene;
  scene.n = 20;
  scene.lx = 12;
  scene.ly = 12;
  auto engine = scene.elastic_box();
  CHECK_THROWS_AS(engine.advance_to(std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(engine.advance_to(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(engine.advance_to(1e300), std::invalid_argument);
  CHECK(engine.steps() == 0);
}
