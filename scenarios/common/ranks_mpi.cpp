// Ranks over MPI. MPI is started only under a launcher: a plain `shaker-eos` never touches
// the MPI runtime, nor pays its start-up.
#include <mpi.h>
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>
#include <tbb/info.h>

#include <algorithm>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ranks.hpp"
#include "shaker/dem/mpi_transport.hpp"

namespace shaker {

namespace {

enum Tag : int { result_tag = 1, ending_tag = 2, stop_tag = 3 };

// The variables Open MPI, MPICH's Hydra and PMIx (srun --mpi=pmix) set in the processes
// they start. Not Slurm's SLURM_PROCID: a batch script has it too (0), and a job array's
// task or merge that runs there is one process, which must not start MPI.
bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

// The rank the launcher gave this process (0 when not launched, or not said).
int launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// This rank's share of the cores it may use (its CPU set): split with the ranks of its
// node whose CPU set is the same, in the order of their ranks.
int node_share_of_cores(int rank) {
  const int usable = tbb::info::default_concurrency();
  cpu_set_t mine;
  CPU_ZERO(&mine);
  if (sched_getaffinity(0, sizeof mine, &mine) != 0) return usable;
  MPI_Comm node;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  int local = 0, local_size = 1;
  MPI_Comm_rank(node, &local);
  MPI_Comm_size(node, &local_size);
  std::vector<cpu_set_t> sets(static_cast<std::size_t>(local_size));
  check(MPI_Allgather(&mine, sizeof mine, MPI_BYTE, sets.data(), sizeof mine, MPI_BYTE, node), "gathering CPU sets");
  MPI_Comm_free(&node);
  int sharing = 0, before = 0;
  for (int k = 0; k < local_size; ++k)
    if (CPU_EQUAL(&sets[std::size_t(k)], &mine)) {
      ++sharing;
      if (k < local) ++before;
    }
  return std::max(1, usable / sharing + (before < usable % sharing ? 1 : 0));
}

}  // namespace

bool Ranks::launched_follower() { return started_by_launcher() && launcher_rank() > 0; }
bool Ranks::launched() { return started_by_launcher(); }

namespace {
int follower_stderr = -1;  // a follower's own stderr while it is held back
}  // namespace

void Ranks::hold_back_follower_output() {
  if (!launched_follower() || follower_stderr >= 0) return;
  follower_stderr = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (follower_stderr >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
  if (null >= 0) ::close(null);
}

void Ranks::restore_follower_output() {
  if (follower_stderr < 0) return;
  ::dup2(follower_stderr, STDERR_FILENO);
  ::close(follower_stderr);
  follower_stderr = -1;
}

Ranks::Ranks(int& argc, char**& argv) : cores_(tbb::info::default_concurrency()) {
  if (!started_by_launcher()) return;
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  initialised_ = true;
  if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("MPI: this MPI cannot run alongside threads");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  followers_running_ = lead() ? size_ - 1 : 0;
  cores_ = node_share_of_cores(rank_);
}

Ranks::~Ranks() {
  transport_.reset();
  if (initialised_) MPI_Finalize();
}

void Ranks::abort(int code) {
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; if it did, nothing here may go on
}

RankTransport* Ranks::transport() {
  if (size_ == 1) return nullptr;
  if (!transport_) transport_ = std::make_unique<MpiTransport>(MPI_COMM_WORLD);
  return transport_.get();
}

std::string Ranks::share_error(const std::string& error) {
  if (size_ == 1) return error;
  std::int64_t length = static_cast<std::int64_t>(error.size());
  MPI_Bcast(&length, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  std::string shared = lead() ? error : std::string(static_cast<std::size_t>(length), ' ');
  if (length > 0) MPI_Bcast(shared.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
  return shared;
}

std::vector<std::int64_t> Ranks::share_list(std::vector<std::int64_t> list) {
  if (size_ == 1) return list;
  std::int64_t length = static_cast<std::int64_t>(list.size());
  MPI_Bcast(&length, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  list.resize(static_cast<std::size_t>(length));
  if (length > 0) MPI_Bcast(list.data(), static_cast<int>(length), MPI_INT64_T, 0, MPI_COMM_WORLD);
  return list;
}

void Ranks::send_result(const std::vector<double>& packed) {
  check(MPI_Send(packed.data(), static_cast<int>(packed.size()), MPI_DOUBLE, 0, result_tag, MPI_COMM_WORLD),
        "sending a result");
}

void Ranks::send_ending(Ending how, const std::string& message) {
  std::string text = std::to_string(static_cast<int>(how)) + " " + message;
  check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, ending_tag, MPI_COMM_WORLD),
        "sending an ending");
  // The lead releases every follower with one stop message, sent once it has every
  // ending if not before: take it, so that no message is left unreceived at MPI_Finalize.
  if (!stop_seen_) {
    MPI_Recv(nullptr, 0, MPI_CHAR, 0, stop_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    stop_seen_ = true;
  }
}

bool Ranks::stop_received() {
  if (stop_seen_ || size_ == 1) return stop_seen_;
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(0, stop_tag, MPI_COMM_WORLD, &flag, &status);
  if (flag) {
    MPI_Recv(nullptr, 0, MPI_CHAR, 0, stop_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    stop_seen_ = true;
  }
  return stop_seen_;
}

void Ranks::collect(const std::function<void(const std::vector<double>&)>& result) {
  if (size_ == 1) return;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return;
    if (status.MPI_TAG == result_tag) {
      int count = 0;
      MPI_Get_count(&status, MPI_DOUBLE, &count);
      std::vector<double> packed(static_cast<std::size_t>(count));
      MPI_Recv(packed.data(), count, MPI_DOUBLE, status.MPI_SOURCE, result_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      result(packed);
    } else if (status.MPI_TAG == ending_tag) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      std::string text(static_cast<std::size_t>(count), ' ');
      MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, ending_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      --followers_running_;
      const auto how = static_cast<Ending>(std::atoi(text.c_str()));
      if (how != Ending::complete) followers_complete_ = false;
      if (how == Ending::failed && follower_failure_.empty())
        follower_failure_ = "rank " + std::to_string(status.MPI_SOURCE) + ": " + text.substr(text.find(' ') + 1);
    } else {
      throw std::runtime_error("MPI: unexpected message tag " + std::to_string(status.MPI_TAG));
    }
  }
}

void Ranks::stop_followers() {
  if (stop_sent_ || !lead() || size_ == 1) return;
  stop_sent_ = true;
  for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, stop_tag, MPI_COMM_WORLD);
}

void Ranks::wait_for_followers(const std::function<void(const std::vector<double>&)>& result,
                               const std::function<bool()>& halt) {
  while (followers_running_ > 0) {
    collect(result);
    if (halt()) stop_followers();
    if (followers_running_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  stop_followers();  // the release each follower waits for after its ending
}

}  // namespace shaker
