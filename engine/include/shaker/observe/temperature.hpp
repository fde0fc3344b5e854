#pragma once
// Granular temperature of the whole system: T = (1/N) sum |v|^2 / 2 (2D, m = 1), and its
// components Tx = <vx^2>, Ty = <vy^2> (the box has no mean flow along y and P_x is
// conserved, so the lab frame is the frame of the system up to the centre-of-mass drift,
// which is subtracted).
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

class TemperatureObserver {
 public:
  static constexpr PairNeeds pair_needs{};
  static constexpr const char* name = "temperature";
  static constexpr std::array<const char*, 4> outputs{"/timeseries/temperature", "/timeseries/temperature_x", "/timeseries/temperature_y", "/timeseries/momentum_x"};

  void sample(const SampleView& s, RunOutput& out) {
    struct Sums { double vx = 0, vy = 0, vx2 = 0, vy2 = 0; };
    const Sums t = reduce_blocks(
        s.vx.size(), Sums{},
        [&](std::size_t b, std::size_t e, Sums a) {
          for (std::size_t i = b; i < e; ++i) {
            a.vx += s.vx[i];
            a.vy += s.vy[i];
            a.vx2 += s.vx[i] * s.vx[i];
            a.vy2 += s.vy[i] * s.vy[i];
          }
          return a;
        },
        [](Sums a, const Sums& b) { return Sums{a.vx + b.vx, a.vy + b.vy, a.vx2 + b.vx2, a.vy2 + b.vy2}; });
    const double n = static_cast<double>(s.vx.size());
    const double tx = t.vx2 / n - (t.vx / n) * (t.vx / n);
    const double ty = t.vy2 / n - (t.vy / n) * (t.vy / n);
    out.append("temperature", 0.5 * (tx + ty));
    out.append("temperature_x", tx);
    out.append("temperature_y", ty);
    out.append("momentum_x", t.vx);
    if (s.in_window) {
      sum_t_ += 0.5 * (tx + ty);
      sum_tx_ += tx;
      sum_ty_ += ty;
      ++samples_;
    }
  }

  void save(hid_t g) const {
    h5::write_array(g, "sums", std::vector<double>{sum_t_, sum_tx_, sum_ty_});
    h5::set_attribute(g, "samples", static_cast<std::int64_t>(samples_));
  }
  void load(hid_t g, RunOutput&) {
    read_checked(g, [&] {
      const auto s = h5::read_doubles(g, "sums", 3);
      for (const double v : s)
        if (!std::isfinite(v)) throw std::runtime_error("sums holds " + std::to_string(v) + ", not a finite sum");
      sum_t_ = s[0], sum_tx_ = s[1], sum_ty_ = s[2];
      samples_ = read_count_attribute(g, "samples");
    });
  }

  void summarize(const SampleView&, Summary& summary) const {
    const double k = samples_ > 0 ? 1.0 / samples_ : 0.0;
    summary.add("mean temperature", sum_t_ * k);
    summary.add("mean temperature x", sum_tx_ * k);
    summary.add("mean temperature y", sum_ty_ * k);
    summary.add("temperature samples", static_cast<double>(samples_));
  }

 private:
  double sum_t_ = 0, sum_tx_ = 0, sum_ty_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace shaker
