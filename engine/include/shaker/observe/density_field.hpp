#pragma once
// The vertically averaged density rho(x, t) = (1/Ly) integral n(x, y, t) dy in bins along
// x, one row per sample, appended to /rho_xt/rho (chunked, compressed, extendable).
#include <array>
#include <cmath>
#include <vector>

#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

class DensityFieldObserver {
 public:
  static constexpr PairNeeds pair_needs{};
  static constexpr bool field_cadence = true;  // sampled at the field interval
  static constexpr const char* name = "density_field";
  static constexpr std::array<const char*, 1> outputs{"/rho_xt"};

  explicit DensityFieldObserver(double bin_width = 4) : bin_width_(bin_width) {}

  void sample(const SampleView& s, RunOutput& out) {
    const std::size_t bins = std::max<std::size_t>(1, std::size_t(std::llround(s.box.lx / bin_width_)));
    const double width = s.box.lx / bins;
    std::vector<double> rho(bins, 0.0);
    for (std::size_t i = 0; i < s.vx.size(); ++i) {
      const double x = s.box.wrap_x(s.particles.x[i]);
      rho[std::min(bins - 1, std::size_t(x / width))] += 1;
    }
    for (auto& r : rho) r /= width * s.box.ly;
    out.append_row("/rho_xt/rho", rho, 64);
    out.append("/rho_xt/time", s.ledger.time);
    if (!wrote_axis_) {
      std::vector<double> centres(bins);
      for (std::size_t b = 0; b < bins; ++b) centres[b] = (b + 0.5) * width;
      h5::Handle g = out.group("/rho_xt");
      h5::write_array(g.get(), "x", centres);
      wrote_axis_ = true;
    }
  }

  void summarize(const SampleView&, Summary&) const {}
  void save(hid_t) const {}
  void load(hid_t, RunOutput& out) { wrote_axis_ = h5::exists(out.file(), "/rho_xt/x"); }

 private:
  double bin_width_;
  bool wrote_axis_ = false;
};

}  // namespace shaker
