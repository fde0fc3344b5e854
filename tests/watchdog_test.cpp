// The watchdog's energy bound (sim/watchdog.hpp) is on the heat, not on the mean flow: a
// gas carried along the periodic x at many thermal speeds (a tilted table's drift) runs
// on; the same energy in disordered motion is a runaway and stops the run.
#include <doctest/doctest.h>

#include <random>
#include <string>
#include <vector>

#include "shaker/sim/watchdog.hpp"

using namespace shaker;

TEST_CASE("a drifting gas runs on; a gas as hot stops the run") {
  constexpr std::size_t n = 2000;
  Particles p;
  p.resize(n);
  std::mt19937_64 gen(3);
  std::normal_distribution<double> thermal(0, 1);  // T = 1, the scale given
  std::vector<double> vx(n), vy(n), hot_x(n), hot_y(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = double(i), p.y[i] = 1, p.id[i] = std::uint32_t(i);
    vx[i] = 20 + thermal(gen), vy[i] = thermal(gen);  // 200 per disk, nearly all of it flow
    hot_x[i] = 20 * thermal(gen), hot_y[i] = 0;      // 200 per disk, all of it heat
  }
  const Watchdog watchdog(1.0);
  CHECK_NOTHROW(watchdog.check_state(p, vx, vy, "drift: "));
  try {
    watchdog.check_state(p, hot_x, hot_y, "hot: ");
    FAIL("a gas 200 times the temperature scale ran on");
  } catch (const WatchdogError& e) {
    CHECK(std::string(e.what()).find("runaway energy") != std::string::npos);
  }
}
