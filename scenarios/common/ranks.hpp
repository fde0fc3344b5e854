#pragma once
// The processes of one sweep (shaker-eos), one ensemble (a phase scene's --ensemble), or
// one system divided over them (a soft-disk run under mpirun: divided_run.hpp). Started
// by an MPI launcher (mpirun -np K, srun), every rank runs its share of the points, the
// members or the disks, and rank 0, the lead, alone owns the result's files: the others,
// the followers, send it each result as it finishes (a sweep's points; an ensemble's
// members are files), and stop when it says so. Started any other way, or built without
// MPI, there is one rank and nothing is sent.
//
// Only the thread that constructed Ranks may call it (MPI_THREAD_FUNNELED): run_points
// hands results and asks whether to stop on that thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace shaker {

class RankTransport;

class Ranks {
 public:
  Ranks(int& argc, char**& argv);
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  // Whether this process is a follower of an MPI launch, known before MPI starts (from
  // the launcher's variables; false in a build without MPI, where every process is alone):
  // a command's refusal, the same on every rank, is then the lead's to say.
  static bool launched_follower();
  // Whether this process was started by an MPI launcher (false in a build without MPI).
  static bool launched();
  // Every rank parses and checks the same command, so a launched follower holds back
  // what it would say on stderr (the lead says it once): called first in a scene's main.
  // Where a follower's messages are its own again (an ensemble's member), it restores them.
  static void hold_back_follower_output();
  static void restore_follower_output();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool lead() const { return rank_ == 0; }

  // The cores this rank may use at once, what `--jobs` left out means: those of its CPU
  // set (a launcher's binding, a scheduler's allocation), shared with the ranks of its
  // node that have the same set, so that ranks left unbound on one machine split its
  // cores rather than each take them all. Alone: every core of its CPU set.
  int cores() const { return cores_; }
  // This rank's share of `total` workers over all the ranks (a --jobs given): total /
  // size, one more on the first total % size ranks. Throws std::invalid_argument naming
  // `flag` when total < size: a rank would run nothing.
  int share_of(int total, const std::string& flag) const {
    if (total < size_)
      throw std::invalid_argument(flag + " " + std::to_string(total) + " is fewer than the " + std::to_string(size_) +
                                  " ranks it is shared over: give each rank at least one, or leave " + flag +
                                  " out for the cores of each rank");
    return total / size_ + (rank_ < total % size_ ? 1 : 0);
  }

  // The lead's word to every rank, returned on every rank: its error ("" to go on).
  std::string share_error(const std::string& error);
  // The lead's list to every rank, returned on every rank.
  std::vector<std::int64_t> share_list(std::vector<std::int64_t> list);

  // A follower's messages to the lead. The ending is its last: it returns once the lead
  // has every follower's ending (or has said stop).
  void send_result(const std::vector<double>& packed);
  enum class Ending : int { complete = 0, stopped = 1, failed = 2 };
  void send_ending(Ending how, const std::string& message = "");
  // A follower: whether the lead has said stop.
  bool stop_received();

  // The lead: hands every result that has arrived to `result` and records the followers'
  // endings. Returns at once.
  void collect(const std::function<void(const std::vector<double>&)>& result);
  // The lead: tells every follower still running to stop starting points.
  void stop_followers();
  // The lead: collects until every follower has ended, telling them to stop once `halt`
  // is true, then releases them.
  void wait_for_followers(const std::function<void(const std::vector<double>&)>& result,
                          const std::function<bool()>& halt = [] { return false; });
  // The engine's collective operations over these ranks (dem/rank_transport.hpp), for
  // one system divided over them; nullptr with one rank.
  RankTransport* transport();
  // Ends every rank of the launch with `code`: for a rank that cannot go on where the
  // others would wait for it.
  [[noreturn]] void abort(int code);

  int followers_running() const { return followers_running_; }
  bool followers_complete() const { return followers_complete_; }
  // The first follower failure, as "rank K: message" ("" if none).
  const std::string& follower_failure() const { return follower_failure_; }

 private:
  int rank_ = 0, size_ = 1, cores_ = 1;
  bool initialised_ = false, stop_sent_ = false, stop_seen_ = false;
  int followers_running_ = 0;
  bool followers_complete_ = true;
  std::string follower_failure_;
  std::unique_ptr<RankTransport> transport_;
};

}  // namespace shaker
