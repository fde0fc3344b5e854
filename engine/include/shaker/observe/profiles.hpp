#pragma once
// Vertical profiles over the window: number density n(y), and Tx(y), Ty(y) with each
// bin's own mean velocity subtracted.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

class ProfileObserver {
 public:
  static constexpr PairNeeds pair_needs{};
  static constexpr const char* name = "profiles";
  static constexpr std::array<const char*, 1> outputs{"/profiles"};

  explicit ProfileObserver(double bin_width = 1) : bin_width_(bin_width) {}

  void sample(const SampleView& s, RunOutput&) {
    if (!s.in_window) return;
    const std::size_t bins = std::max<std::size_t>(1, std::size_t(std::ceil(s.box.ly / bin_width_)));
    if (count_.empty()) {
      for (auto* v : {&count_, &vx_, &vy_, &vx2_, &vy2_}) v->assign(bins, 0.0);
    } else if (count_.size() != bins) {
      throw std::runtime_error("profiles: the checkpoint holds " + std::to_string(count_.size()) +
                               " bins, the box and --profile-bin make " + std::to_string(bins));
    }
    // Serial: a sample is rare next to the steps between samples.
    for (std::size_t i = 0; i < s.vx.size(); ++i) {
      const double y = s.particles.y[i];
      const std::size_t b = std::min(bins - 1, std::size_t(std::max(0.0, y / bin_width_)));
      count_[b] += 1;
      vx_[b] += s.vx[i];
      vy_[b] += s.vy[i];
      vx2_[b] += s.vx[i] * s.vx[i];
      vy2_[b] += s.vy[i] * s.vy[i];
    }
    ++samples_;
  }

  void summarize(const SampleView&, Summary&) const {}

  void save(hid_t g) const {
    h5::write_array(g, "count", count_);
    h5::write_array(g, "vx", vx_);
    h5::write_array(g, "vy", vy_);
    h5::write_array(g, "vx2", vx2_);
    h5::write_array(g, "vy2", vy2_);
    h5::set_attribute(g, "samples", static_cast<std::int64_t>(samples_));
  }
  // The bins are checked against the box at the next sample, which knows it.
  void load(hid_t g, RunOutput&) {
    read_checked(g, [&] {
      const std::size_t bins = h5::length(g, "count");
      for (const auto& [key, v] :
           {std::pair{"count", &count_}, {"vx", &vx_}, {"vy", &vy_}, {"vx2", &vx2_}, {"vy2", &vy2_}}) {
        *v = h5::read_doubles(g, key, bins);
        for (const double x : *v)
          if (!std::isfinite(x))
            throw std::runtime_error(std::string(key) + " holds " + std::to_string(x) + ", not a finite sum");
      }
      for (const double c : count_)
        if (!(c >= 0)) throw std::runtime_error("count holds " + std::to_string(c) + ", not a count");
      samples_ = read_count_attribute(g, "samples");
    });
  }

  void write(const SampleView& s, RunOutput& out) const {
    const std::size_t bins = count_.size();
    std::vector<double> y(bins), n(bins), tx(bins), ty(bins);
    for (std::size_t b = 0; b < bins; ++b) {
      y[b] = (b + 0.5) * bin_width_;
      const double width = std::min(bin_width_, s.box.ly - b * bin_width_);
      n[b] = samples_ ? count_[b] / (samples_ * s.box.lx * width) : 0.0;
      const double c = count_[b];
      // A bin no disk visited has no temperature: NaN, as docs/output.md says.
      tx[b] = c > 0 ? vx2_[b] / c - (vx_[b] / c) * (vx_[b] / c) : NAN;
      ty[b] = c > 0 ? vy2_[b] / c - (vy_[b] / c) * (vy_[b] / c) : NAN;
    }
    h5::Handle g = out.group("/profiles");
    h5::write_array(g.get(), "y", y);
    h5::write_array(g.get(), "density", n);
    h5::write_array(g.get(), "temperature_x", tx);
    h5::write_array(g.get(), "temperature_y", ty);
    h5::set_attribute(g.get(), "samples", static_cast<std::int64_t>(samples_));
  }

 private:
  double bin_width_;
  std::vector<double> count_, vx_, vy_, vx2_, vy2_;
  std::uint64_t samples_ = 0;
};

}  // namespace shaker
