#include "sweep_ranks.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "common/run_scene.hpp"

namespace shaker::eos {

bool run_share(Ranks& ranks, SweepFile* file, const SceneOptions& o, const PointPlan& plan,
               const std::vector<SweepPoint>& todo, int jobs, std::size_t max_points, bool quiet) {
  std::vector<SweepPoint> share;
  for (std::size_t k = static_cast<std::size_t>(ranks.rank()); k < todo.size(); k += std::size_t(ranks.size()))
    share.push_back(todo[k]);
  std::size_t finished = 0;
  auto record = [&](const PointResult& r) {
    file->add(r);
    ++finished;
    if (!quiet)
      std::fprintf(stderr, "  [%zu/%zu] q %g n0 %.4g seed %llu: pxx %.5g, T %.4g%s%s%s (%.1f s)\n", finished,
                   todo.size(), r.q, r.n0, (unsigned long long)r.seed, r.pxx, r.temperature,
                   r.stationary ? "" : ", not stationary", r.homogeneous ? "" : ", inhomogeneous along x",
                   r.collapsed ? ", collapsed (TC model)" : "", r.wall_seconds);
  };
  auto record_packed = [&](const std::vector<double>& packed) { record(unpack_result(packed)); };
  auto done = [&](const PointResult& r) {
    if (ranks.lead()) record(r);
    else ranks.send_result(pack_result(r));
  };
  auto halt = [&] {
    return stop_requested() || (max_points > 0 && finished >= max_points) || !ranks.follower_failure().empty();
  };
  auto stop = [&] {
    if (!ranks.lead()) return stop_requested() || ranks.stop_received();
    ranks.collect(record_packed);
    const bool halting = halt();
    if (halting) ranks.stop_followers();
    return halting;
  };
  const int workers = std::min<int>(jobs, std::max<std::size_t>(1, share.size()));
  if (!ranks.lead()) {
    try {
      const bool ran_all = run_points(o, plan, share, workers, done, stop);
      ranks.send_ending(ran_all ? Ranks::Ending::complete : Ranks::Ending::stopped);
      return ran_all;
    } catch (const std::exception& e) {
      ranks.send_ending(Ranks::Ending::failed, e.what());
      throw;
    }
  }
  bool ran_all = false;
  try {
    ran_all = run_points(o, plan, share, workers, done, stop);
  } catch (...) {
    ranks.stop_followers();
    ranks.wait_for_followers([](const std::vector<double>&) {});
    throw;
  }
  if (!ran_all) ranks.stop_followers();
  ranks.wait_for_followers(record_packed, halt);
  if (!ranks.follower_failure().empty()) throw std::runtime_error(ranks.follower_failure());
  return ran_all && ranks.followers_complete() && finished == todo.size();
}

}  // namespace shaker::eos
