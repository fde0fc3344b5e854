#pragma once
// Disk-disk collisions (contacts begun) and the collision rate per particle,
// 2 N_coll / (N t): each collision counted for both partners. Wall hits apart.
#include <array>

#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/observe/window.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

class CollisionObserver {
 public:
  static constexpr PairNeeds pair_needs{.contacts = true};
  static constexpr const char* name = "collisions";
  static constexpr std::array<const char*, 2> outputs{"/timeseries/collisions", "/timeseries/bottom_wall_hits"};

  void sample(const SampleView& s, RunOutput& out) {
    window_.open_if_due(s.ledger, s.in_window);
    out.append("collisions", static_cast<double>(s.ledger.pairs.contacts_begun));
    out.append("bottom_wall_hits", static_cast<double>(s.ledger.bottom_wall_hits));
  }

  void save(hid_t g) const { window_.save(g); }
  void load(hid_t g, RunOutput&) { window_.load(g); }

  void summarize(const SampleView& s, Summary& summary) const {
    const double elapsed = window_.elapsed(s.ledger);
    const double in_window = window_.open() ? double(s.ledger.pairs.contacts_begun - window_.start().pairs.contacts_begun) : 0;
    summary.add("collisions", static_cast<double>(s.ledger.pairs.contacts_begun));
    summary.add("collision rate per particle", elapsed > 0 ? 2 * in_window / (s.vx.size() * elapsed) : 0.0);
    summary.add("bottom wall hits", static_cast<double>(s.ledger.bottom_wall_hits));
    summary.add("top wall hits", static_cast<double>(s.ledger.top_wall_hits));
  }

 private:
  MeasurementWindow window_;
};

}  // namespace shaker
