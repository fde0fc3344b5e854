#pragma once
// Optional particle snapshots (positions, velocities at the sample time, ids) under
// /snapshots/NNNNNN, with the time as an attribute; XDMF-free so h5py reads them directly.
#include <array>
#include <vector>

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/io/snapshot_groups.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

class SnapshotObserver {
 public:
  static constexpr PairNeeds pair_needs{};
  static constexpr bool field_cadence = true;
  static constexpr const char* name = "snapshots";
  static constexpr std::array<const char*, 1> outputs{"/snapshots"};

  // interval 0: no snapshots.
  explicit SnapshotObserver(double interval = 0) : interval_(interval) {}

  void sample(const SampleView& s, RunOutput& out) {
    if (interval_ <= 0 || s.ledger.time + 1e-9 < next_) return;
    next_ = s.ledger.time + interval_;
    h5::Handle g = out.group(snapshot_path(count_++));
    h5::set_attribute(g.get(), "time", s.ledger.time);
    std::vector<double> x(s.particles.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = s.box.wrap_x(s.particles.x[i]);
    h5::write_array(g.get(), "x", x);
    h5::write_array(g.get(), "y", s.particles.y);
    h5::write_array(g.get(), "vx", s.vx);
    h5::write_array(g.get(), "vy", s.vy);
    h5::write_array(g.get(), "id", s.particles.id);
  }

  void summarize(const SampleView&, Summary&) const {}

  void save(hid_t g) const {
    h5::set_attribute(g, "next", next_);
    h5::set_attribute(g, "count", static_cast<std::int64_t>(count_));
  }
  // Drops the snapshots a stopped run wrote after its checkpoint.
  void load(hid_t g, RunOutput& out) {
    read_checked(g, [&] {
      next_ = read_finite_attribute(g, "next");
      count_ = read_count_attribute(g, "count");
    });
    const std::size_t after = snapshots_from(out.file(), count_);
    for (std::size_t k = count_; k < count_ + after; ++k) h5::remove(out.file(), snapshot_path(k));
  }

 private:
  double interval_;
  double next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace shaker
