#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include "shaker/io/h5_file.hpp"

namespace shaker::eos {

namespace {

std::string with_error(const analysis::Estimate& e) {
  char text[96];
  std::snprintf(text, sizeof text, "%.5g +- %.2g", e.value, e.error);
  return text;
}

}  // namespace

void report_analysis(std::vector<PointResult> results, const analysis::LoopSettings& loop, RunOutput* out,
                     Summary& summary) {
  std::sort(results.begin(), results.end(), [](const PointResult& a, const PointResult& b) {
    return std::tie(a.q, a.n0, a.seed) < std::tie(b.q, b.n0, b.seed);
  });
  std::map<double, std::map<double, std::vector<double>>> by_q;  // q -> n0 -> p_xx per seed
  // A collapsed point measured the TC model, not inelastic hard disks: it stays out of the
  // fits.
  std::size_t flagged = 0, collapsed = 0, imprecise = 0;
  for (const PointResult& r : results) {
    if (r.collapsed)
      ++collapsed;
    else
      by_q[r.q][r.n0].push_back(r.pxx);
    if (!r.stationary || !r.homogeneous || r.collapsed) ++flagged;
    if (!r.pxx_error_reached) ++imprecise;
  }
  summary.add("points", static_cast<double>(results.size()));
  summary.add("points flagged", static_cast<double>(flagged));
  summary.add("points collapsed", static_cast<double>(collapsed));
  // Points that reached their --max-collisions before their p_xx reached --pxx-error.
  summary.add("points short of the precision target", static_cast<double>(imprecise));
  std::vector<double> qs;
  std::vector<analysis::LoopAnalysis> loops;
  int index = 0;
  for (const auto& [q, curve] : by_q) {
    std::vector<analysis::StatePoint> points;
    for (const auto& [n0, values] : curve) {
      if (values.size() < 2 && collapsed > 0) {
        std::printf("q %g: n0 %g left out (its other seeds collapsed)\n", q, n0);
        continue;
      }
      points.push_back({n0, values});
    }
    // Where the analysis of this q is stored (nowhere for a report of a finished file).
    h5::Handle g = out ? out->group("/analysis/q" + std::to_string(index++)) : h5::Handle{};
    auto store = [&](const std::string& name, auto value) {
      if (out) h5::set_attribute(g.get(), name, value);
    };
    store("q", q);
    if (!loop.fits_all()) {
      const auto inside = std::count_if(points.begin(), points.end(),
                                        [&](const analysis::StatePoint& p) { return loop.fits(p.n0); });
      std::printf("q %g: fitted over n0 from %g to %g: %td of its %zu densities\n", q, loop.fit_n0_min,
                  loop.fit_n0_max, inside, points.size());
      store("fit_n0_min", loop.fit_n0_min);
      store("fit_n0_max", loop.fit_n0_max);
    }
    analysis::LoopAnalysis a;
    try {
      a = analysis::analyse_loop(points, loop);
    } catch (const std::invalid_argument& e) {
      std::printf("q %g: not analysed: %s\n", q, e.what());
      store("not_analysed", std::string(e.what()));
      continue;
    }
    const analysis::LoopShape& shape = a.shape;
    std::printf("q %g: loop %s (steepest slope %.4g +- %.2g at n0 = %.4g; bootstrap share with a loop %.2f)\n", q,
                shape.loop ? "yes" : "no", shape.steepest_slope, shape.steepest_slope_error, shape.steepest_n0,
                a.loop_share);
    // No loop, yet a falling slope as steep as `significance` errors below the measured
    // one is not excluded: the points cannot tell a monotonic curve from a shallow loop.
    const bool undecided =
        !shape.loop && shape.steepest_slope - loop.significance * shape.steepest_slope_error < 0;
    if (undecided)
      std::printf("  too noisy to decide: a slope down to %.4g is within %g errors; more collisions per point "
                  "(--pxx-error, --collisions) or --seeds would decide\n",
                  shape.steepest_slope - loop.significance * shape.steepest_slope_error, loop.significance);
    store("loop", std::int64_t(shape.loop));
    store("decided", std::int64_t(!undecided));
    store("steepest_slope", shape.steepest_slope);
    store("steepest_slope_error", shape.steepest_slope_error);
    store("steepest_n0", shape.steepest_n0);
    store("loop_share", a.loop_share);
    if (out)
      h5::write_array(g.get(), "fit_coefficients",
                      std::vector<double>(a.fit.coefficients.data(), a.fit.coefficients.data() + a.fit.coefficients.size()));
    store("fit_centre", a.fit.centre);
    store("fit_scale", a.fit.scale);
    store("fit_chi2", a.fit.chi2);
    store("fit_dof", std::int64_t(a.fit.dof));
    if (shape.loop && !(std::isfinite(shape.spinodal_low) && std::isfinite(shape.spinodal_high))) {
      // The falling branch runs into an edge of the sweep: its extremes are not measured.
      std::printf("  spinodals: %s, %s (the loop runs past the sweep's densities)\n",
                  std::isfinite(shape.spinodal_low) ? with_error(a.spinodal_low).c_str() : "below them",
                  std::isfinite(shape.spinodal_high) ? with_error(a.spinodal_high).c_str() : "above them");
    } else if (shape.loop) {
      std::printf("  spinodals %s, %s; Maxwell n0 %s\n", with_error(a.spinodal_low).c_str(),
                  with_error(a.spinodal_high).c_str(), with_error(a.maxwell).c_str());
      std::printf("  loop p_xx from %s down to %s: depth %s\n", with_error(a.loop_top).c_str(),
                  with_error(a.loop_bottom).c_str(), with_error(a.loop_depth).c_str());
      for (const auto& [name, e] : {std::pair{"spinodal_low", a.spinodal_low}, {"spinodal_high", a.spinodal_high},
                                    {"maxwell", a.maxwell}, {"loop_top", a.loop_top}, {"loop_bottom", a.loop_bottom},
                                    {"loop_depth", a.loop_depth}}) {
        store(name, e.value);
        store(std::string(name) + "_error", e.error);
      }
      std::printf("  normal form at the Maxwell point: p_xx - p_M = %.4g d + %.4g d^3, its phases at %s, %s\n",
                  shape.normal_form_b, shape.normal_form_c, with_error(a.normal_form_low).c_str(),
                  with_error(a.normal_form_high).c_str());
      store("normal_form_b", shape.normal_form_b);
      store("normal_form_c", shape.normal_form_c);
      for (const auto& [name, e] : {std::pair{"normal_form_low", a.normal_form_low},
                                    {"normal_form_high", a.normal_form_high}}) {
        store(name, e.value);
        store(std::string(name) + "_error", e.error);
      }
      if (shape.coexistence_found) {
        std::printf("  coexistence %s, %s at p_xx %s\n", with_error(a.coexistence_low).c_str(),
                    with_error(a.coexistence_high).c_str(), with_error(a.coexistence_pressure).c_str());
        for (const auto& [name, e] : {std::pair{"coexistence_low", a.coexistence_low},
                                      {"coexistence_high", a.coexistence_high},
                                      {"coexistence_pressure", a.coexistence_pressure}}) {
          store(name, e.value);
          store(std::string(name) + "_error", e.error);
        }
      } else {
        std::printf("  coexistence: outside the sweep's densities\n");
      }
    }
    qs.push_back(q);
    loops.push_back(a);
  }
  const analysis::CriticalPoint c = analysis::critical_point(qs, loops);
  if (c.bracketed) {
    summary.add("critical q", with_error(c.q));
    summary.add("critical n0", with_error(c.n0));
    summary.add("critical point from q", double(c.q_used));
  } else {
    summary.add("critical point", std::string("not bracketed by the sweep's q"));
  }
}


}  // namespace shaker::eos
