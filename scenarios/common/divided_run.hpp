#pragma once
// One soft-disk run divided over the ranks of an MPI launch (mpirun -np R shaker-box ...):
// every rank steps its share of the disks (dem/tile_ranks.hpp), and rank 0, the lead,
// runs the scene as one process does (run_scene.hpp): it samples, writes the output and
// the checkpoints, prints, and decides when to stop. What it decides from the wall clock
// (the slices between stop checks, the checkpoints) or from a signal differs from rank
// to rank, so the followers decide nothing: the lead's engine is a RankLead, which tells
// them each thing it does that needs them (advance to t, gather the disks for a sample,
// gather the state for a checkpoint), and each follower does what it is told
// (follow_lead) until the lead says the run is over.
#include <bit>
#include <cstdint>
#include <exception>
#include <vector>

#include "ranks.hpp"
#include "shaker/dem/dem_state.hpp"
#include "shaker/state/particles.hpp"

namespace shaker {

enum class RankCommand : std::int64_t { advance = 1, gather = 2, state = 3, finish = 4 };

// The lead's engine: the engine of its rank, telling the followers each step it takes.
// Made before the engine, so that whatever ends the lead's run (an error of its own, as a
// failed write or a damaged checkpoint) releases the followers.
template <class Engine>
class RankLead {
 public:
  explicit RankLead(Ranks& ranks) : ranks_(&ranks) {}
  RankLead(const RankLead&) = delete;
  RankLead& operator=(const RankLead&) = delete;
  ~RankLead() {
    if (!started_)
      ranks_->share_error("the lead did not start");  // the followers make no engine
    else
      finish();
  }

  // Just before the lead makes its engine: the followers make theirs.
  void starting() {
    ranks_->share_error("");
    started_ = true;
  }
  void attach(Engine& engine) { e_ = &engine; }

  void advance_to(double t) {
    tell(RankCommand::advance, std::bit_cast<std::int64_t>(t));
    gathered_ = false;
    e_->advance_to(t);
  }
  const Particles& particles() const {
    gather();
    return e_->particles();
  }
  void synchronized_velocities(std::vector<double>& vx, std::vector<double>& vy) const {
    gather();
    e_->synchronized_velocities(vx, vy);
  }
  // The whole system's state (the followers send theirs): what a checkpoint saves.
  DemState state() const {
    tell(RankCommand::state);
    gathered_ = true;  // the state gathers the disks too
    return e_->gathered_state();
  }
  double time() const { return e_->time(); }
  const auto& ledger() const { return e_->ledger(); }  // whole on the lead
  const auto& settings() const { return e_->settings(); }
  std::uint64_t steps() const { return e_->steps(); }
  const auto& phase_times() const { return e_->phase_times(); }

  // The run is over: the followers end (with 0: the lead ends with the run's status,
  // once its files are closed, and a follower that ended first with a failure would have
  // the launcher end the lead before).
  void finish() {
    if (finished_) return;
    finished_ = true;
    tell(RankCommand::finish);
  }

 private:
  void gather() const {
    if (gathered_) return;
    tell(RankCommand::gather);
    gathered_ = true;
    e_->gather_particles();
  }
  void tell(RankCommand what, std::int64_t value = 0) const {
    ranks_->share_list({static_cast<std::int64_t>(what), value});
  }

  Engine* e_ = nullptr;
  Ranks* ranks_;
  bool started_ = false;
  mutable bool gathered_ = false;  // the followers' disks are here, as of now
  bool finished_ = false;
};

// A follower's part of the run: what the lead tells, until it says the run is over;
// then 0 (the lead gives the run's status). An engine error is every rank's (the step's decisions
// are taken from values reduced over the ranks), so the lead has it too and reports it:
// the follower goes on doing what it is told.
template <class Engine>
int follow_lead(Engine& engine, Ranks& ranks) {
  for (;;) {
    const std::vector<std::int64_t> told = ranks.share_list({});
    switch (static_cast<RankCommand>(told.at(0))) {
      case RankCommand::advance:
        try {
          engine.advance_to(std::bit_cast<double>(told.at(1)));
        } catch (const std::exception&) {
        }
        break;
      case RankCommand::gather:
        engine.gather_particles();
        break;
      case RankCommand::state:
        (void)engine.gathered_state();
        break;
      case RankCommand::finish:
        return 0;
    }
  }
}

}  // namespace shaker
