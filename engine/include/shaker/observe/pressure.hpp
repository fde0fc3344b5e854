#pragma once
// Horizontal pressure p_xx = [ sum_i m vx_i^2 + sum_pairs x_ij F_ij,x ] / (Lx Ly): the
// kinetic part sampled, the collisional virial integrated over every step of the window.
// And, as an independent check, the pressure on the top wall: the normal momentum it gave
// the disks over the window, per time and length (p_yy at y = Ly).
#include <array>

#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/observe/window.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

class PressureObserver {
 public:
  static constexpr PairNeeds pair_needs{.virial = true};
  static constexpr const char* name = "pressure";
  static constexpr std::array<const char*, 1> outputs{"/timeseries/pxx_kinetic"};

  void sample(const SampleView& s, RunOutput& out) {
    window_.open_if_due(s.ledger, s.in_window);
    const double mean_vx = sum(s, [&](std::size_t i) { return s.vx[i]; }) / s.vx.size();
    const double kinetic = sum(s, [&](std::size_t i) { return (s.vx[i] - mean_vx) * (s.vx[i] - mean_vx); }) / s.box.area();
    out.append("pxx_kinetic", kinetic);
    if (s.in_window) {
      kinetic_sum_ += kinetic;
      ++samples_;
    }
  }

  void save(hid_t g) const {
    window_.save(g);
    h5::set_attribute(g, "kinetic_sum", kinetic_sum_);
    h5::set_attribute(g, "samples", static_cast<std::int64_t>(samples_));
  }
  void load(hid_t g, RunOutput&) {
    window_.load(g);
    read_checked(g, [&] {
      kinetic_sum_ = read_finite_attribute(g, "kinetic_sum");
      samples_ = read_count_attribute(g, "samples");
    });
  }

  void summarize(const SampleView& s, Summary& summary) const {
    const double kinetic = samples_ ? kinetic_sum_ / samples_ : 0.0;
    const double elapsed = window_.elapsed(s.ledger);
    const double virial = elapsed > 0 ? (s.ledger.pairs.virial_xx_time_integral -
                                         window_.start().pairs.virial_xx_time_integral) / (elapsed * s.box.area())
                                      : 0.0;
    summary.add("pxx", kinetic + virial);
    summary.add("pxx kinetic", kinetic);
    summary.add("pxx collisional", virial);
    summary.add("pyy top wall", elapsed > 0 ? (s.ledger.top_wall_impulse - window_.start().top_wall_impulse) /
                                                   (elapsed * s.box.lx)
                                             : 0.0);
  }

 private:
  template <class F>
  static double sum(const SampleView& s, F f) {
    return reduce_blocks(
        s.vx.size(), 0.0,
        [&](std::size_t b, std::size_t e, double a) {
          for (std::size_t i = b; i < e; ++i) a += f(i);
          return a;
        },
        [](double a, double b) { return a + b; });
  }
  MeasurementWindow window_;
  double kinetic_sum_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace shaker
