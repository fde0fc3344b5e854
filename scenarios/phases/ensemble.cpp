#include "ensemble.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "common/array_task.hpp"
#include "common/output_flags.hpp"
#include "common/ranks.hpp"
#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "shaker/analysis/mean_error.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"

extern char** environ;

namespace shaker {

std::string member_path(const std::string& out, std::uint64_t seed) {
  return tagged_path(out, "seed" + std::to_string(seed));
}

namespace {

// The flags the ensemble sets for each member, taken off this process's command line.
const std::set<std::string> member_valued = {"--out", "--seed", "--ensemble", "--jobs", "--member"};
const std::set<std::string> member_bare = {"--overwrite", "--quiet", "--merge"};

std::vector<std::string> shared_args(int argc, char** argv, bool& threads_given) {
  std::vector<std::string> args;
  threads_given = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const std::string name = a.substr(0, a.find('='));
    if (name == "--threads") threads_given = true;
    if (member_valued.count(name)) {
      if (a == name) ++k;  // its value is the next argument
      continue;
    }
    if (member_bare.count(name)) continue;
    args.push_back(a);
  }
  return args;
}

struct Member {
  std::uint64_t seed = 0;
  std::string out;
  pid_t pid = -1;
  int status = -1;  // exit status once finished
};

// The launcher's variables, which a member must not take for its own: it is a process
// of its own, not a rank.
std::vector<char*> member_environment() {
  std::vector<char*> env;
  for (char** v = environ; *v != nullptr; ++v) {
    const std::string_view name(*v);
    if (name.starts_with("OMPI_") || name.starts_with("PMIX_") || name.starts_with("PMI_") ||
        name.starts_with("SLURM_PROCID="))
      continue;
    env.push_back(*v);
  }
  env.push_back(nullptr);
  return env;
}

// The argv of an exec of this program: `name`, then `args`, pointing into both (which
// must outlive it).
std::vector<char*> exec_argv(std::string& name, std::vector<std::string>& args) {
  std::vector<char*> argv{name.data()};
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

pid_t spawn(std::string program, std::vector<std::string> args) {
  std::vector<char*> cargs = exec_argv(program, args);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // A process group of its own: a terminal's ^C reaches this process only, which passes
  // one stop on (two would end a member without its last checkpoint).
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  // The members' summaries would interleave: the ensemble reads them from their files.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> env = member_environment();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attr, cargs.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start a member run: " + std::string(std::strerror(rc)));
  return pid;
}

// A member's summary figure: its number, or nan where the member has none (text such as
// "none (...)", or no such line).
double figure_of(const h5::File& f, const std::string& name) {
  if (!h5::exists(f.id(), "/summary")) return std::nan("");
  h5::Handle s = h5::open_group(f.id(), "/summary");
  if (!h5::has_attribute(s.get(), name)) return std::nan("");
  try {
    return h5::read_double_attribute(s.get(), name);
  } catch (const std::exception&) {
    return std::nan("");
  }
}

std::string dataset_name(std::string figure) {
  std::replace(figure.begin(), figure.end(), ' ', '_');
  return figure;
}

// The distribution of one figure over the members that have it.
void summarize_figure(const std::string& name, const std::vector<double>& values, Summary& s) {
  std::vector<double> v;
  for (const double x : values)
    if (std::isfinite(x)) v.push_back(x);
  s.add(name + " members", double(v.size()));
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  const analysis::MeanError m = analysis::mean_error(v);
  s.add(name + " mean", m.mean);
  if (v.size() > 1) s.add(name + " mean error", m.error);
  s.add(name + " median", v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
  s.add(name + " min", v.front());
  s.add(name + " max", v.back());
}

// Refuses, before any member runs, a member's file that is not this ensemble's member of
// seed `seed`: not a file of `program`, another seed, or another trajectory's flags
// (compared by value, as a resume compares them). A completed member must also have run
// to the ensemble's --t-end; a stopped one (its checkpoint) may continue to it.
void check_member(const std::string& program, const std::string& config, const std::string& path,
                  std::uint64_t seed, bool completed) {
  const std::string what = "--ensemble: the member " + path;
  std::string stored;
  if (completed) {
    try {
      const h5::File f = h5::File::open_read(path);
      const h5::Handle root = h5::open_group(f.id(), "/");
      const std::string writer =
          h5::has_attribute(root.get(), "program") ? h5::read_string_attribute(root.get(), "program") : "";
      // Files of older builds say "shaker" whatever wrote them: their flags decide below.
      require(writer == program || writer == "shaker",
              what + " was written by " + (writer.empty() ? "no shaker program" : writer) + ", not " + program +
                  ": move it away, or give --overwrite");
      require(!h5::exists(f.id(), "/members"),
              what + " is an ensemble's file, not a member's: move it away, or give --overwrite");
      stored = h5::has_attribute(root.get(), "config") ? h5::read_string_attribute(root.get(), "config") : "";
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception&) {
      throw std::invalid_argument(what + " is not a readable shaker result: move it away, or give --overwrite");
    }
  } else {
    try {
      stored = read_checkpoint_config(path + ".checkpoint");
    } catch (const std::exception& e) {
      throw std::invalid_argument(what + ".checkpoint cannot be resumed (" + e.what() +
                                  "): move it away, or give --overwrite");
    }
  }
  auto mine = trajectory_keys(stored), wanted = trajectory_keys(config);
  const std::string member_seed = std::to_string(seed);
  if (!mine.count("seed") || mine.at("seed").second != canonical_value(member_seed))
    throw std::invalid_argument(what + " has --seed " + (mine.count("seed") ? mine.at("seed").first : "(unset)") +
                                ", not " + member_seed + ": move it away, or give --overwrite");
  for (const char* key : {"seed", "ensemble", "out", "jobs", "member", "merge"}) mine.erase(key), wanted.erase(key);
  if (completed) {
    auto t_end = [](const std::string& text) {
      for (std::size_t at = 0; at < text.size();) {
        const std::size_t eol = std::min(text.find('\n', at), text.size());
        if (text.compare(at, 6, "t-end=") == 0) return canonical_value(text.substr(at + 6, eol - at - 6));
        at = eol + 1;
      }
      return std::string("(unset)");
    };
    if (t_end(stored) != t_end(config))
      throw std::invalid_argument(what + " ran to another --t-end: move it away, or give --overwrite");
  }
  for (const auto& [key, value] : wanted) {
    const auto it = mine.find(key);
    if (it == mine.end() || it->second.second != value.second)
      throw std::invalid_argument(what + " has --" + key + " " + (it == mine.end() ? "(unset)" : it->second.first) +
                                  ", not the ensemble's " + value.first + ": move it away, or give --overwrite");
  }
  for (const auto& [key, value] : mine)
    if (!wanted.count(key))
      throw std::invalid_argument(what + " has --" + key + " " + value.first +
                                  ", which the ensemble does not set: move it away, or give --overwrite");
}

// The member's command line, as the ensemble runs it: this process's flags with the
// member's seed and output, continuing it where it stopped.
std::vector<std::string> member_args(const std::vector<std::string>& shared, const SceneOptions& o,
                                     const std::string& out, std::uint64_t seed) {
  std::vector<std::string> args = shared;
  args.insert(args.end(), {"--ensemble", "0", "--seed", std::to_string(seed), "--out", out});
  if (o.overwrite)
    args.push_back("--overwrite");
  else if (std::filesystem::exists(out + ".checkpoint") &&
           (std::filesystem::exists(out + ".partial") || std::filesystem::exists(checkpoint_output_path_for(out))))
    args.push_back("--resume");
  return args;
}

// --member: this process becomes the member's run, so that the scheduler's signals (a
// time limit's SIGTERM) reach the run itself, which stops with a checkpoint.
int run_member(const std::string& program, const SceneOptions& o, const std::string& config, int argc, char** argv,
               const EnsembleSettings& e) {
  const std::size_t k =
      array_task_index("--member", e.member, std::size_t(e.members), "the ensemble's last member", "--ensemble");
  const std::uint64_t seed = o.seed + k;
  const std::string out = member_path(RunFiles::resolve(o.out), seed);
  RunFiles::check_name_length(out, "--out " + o.out);
  const bool completed = !o.overwrite && std::filesystem::exists(out);
  const bool stopped = !o.overwrite && !completed && std::filesystem::exists(out + ".checkpoint");
  if (completed || stopped) check_member(program, config, out, seed, completed);
  const std::string which = "member " + std::to_string(k) + " of " + std::to_string(e.members) + " (seed " +
                            std::to_string(seed) + ")";
  if (o.check) {
    print_checked(program, which + " to " + out + (completed ? ", completed" : stopped ? ", to continue" : ""));
    return 0;
  }
  if (completed) {  // a task run again (a requeue) finds its work done
    if (!o.quiet) std::fprintf(stderr, "%s: %s completed before: %s\n", program.c_str(), which.c_str(), out.c_str());
    return 0;
  }
  bool threads_given = false;
  std::vector<std::string> args = member_args(shared_args(argc, argv, threads_given), o, out, seed);
  if (o.quiet) args.push_back("--quiet");
  std::string name = program;
  std::vector<char*> cargs = exec_argv(name, args);
  std::fflush(nullptr);
  ::execv("/proc/self/exe", cargs.data());
  throw std::runtime_error("cannot start " + which + ": " + std::string(std::strerror(errno)));
}

// What is left to run of the ensemble of `o`: every member, completed before or not,
// with its file checked as this ensemble's; `todo` the ones to run. Throws
// std::invalid_argument for a member's file that belongs to another run, and under
// --merge while one has not completed.
void plan_members(const std::string& program, const SceneOptions& o, const std::string& config,
                  const EnsembleSettings& e, const std::string& ensemble_out, std::vector<Member>& members,
                  std::vector<std::size_t>& todo) {
  // The last member's seed has the most digits, so the longest names.
  RunFiles::check_name_length(member_path(ensemble_out, o.seed + std::uint64_t(e.members - 1)), "--out " + o.out);
  members.assign(std::size_t(e.members), Member{});
  todo.clear();
  for (std::size_t k = 0; k < members.size(); ++k) {
    Member& m = members[k];
    m.seed = o.seed + k;
    m.out = member_path(ensemble_out, m.seed);
    if (std::filesystem::exists(m.out) && !o.overwrite) {
      check_member(program, config, m.out, m.seed, true);
      m.status = 0;  // completed by an earlier invocation
    } else {
      if (!o.overwrite && std::filesystem::exists(m.out + ".checkpoint"))
        check_member(program, config, m.out, m.seed, false);
      todo.push_back(k);
    }
  }
  if (e.merge && !todo.empty()) {
    const Member& m = members[todo.front()];
    const bool stopped = std::filesystem::exists(m.out + ".checkpoint");
    const std::string index = std::to_string(todo.front());
    throw std::invalid_argument("--merge: " + std::to_string(todo.size()) + " of " + std::to_string(e.members) +
                                (todo.size() == 1 ? " members has" : " members have") +
                                " not completed; the first, member " + index + " (seed " + std::to_string(m.seed) +
                                "): " + m.out + (stopped ? " stopped at its checkpoint" : " is missing") +
                                " (run it with --member " + index + ")");
  }
}

// Runs the members `share` names, `jobs` at a time, as child processes, until they have
// all ended; once `stop()` is true the running ones are asked to stop (SIGINT, once) and
// no more start. Each member's exit status lands in its `status`.
void run_members(const std::string& program, const SceneOptions& o, std::vector<Member>& members,
                 const std::vector<std::size_t>& share, int jobs, const std::vector<std::string>& shared,
                 bool threads_given, int cores, const std::function<bool()>& stop) {
  std::size_t next = 0, running = 0, finished = 0;
  bool passed_stop = false;
  std::map<pid_t, std::size_t> by_pid;
  while ((next < share.size() && !passed_stop) || running > 0) {
    if (!passed_stop && stop()) {
      for (const auto& [pid, k] : by_pid) ::kill(pid, SIGINT);
      passed_stop = true;
    }
    while (!passed_stop && running < std::size_t(jobs) && next < share.size()) {
      Member& m = members[share[next++]];
      std::vector<std::string> args = member_args(shared, o, m.out, m.seed);
      args.push_back("--quiet");
      if (!threads_given) args.insert(args.end(), {"--threads", std::to_string(std::max(1, cores / jobs))});
      m.pid = spawn(program, args);
      by_pid[m.pid] = std::size_t(&m - members.data());
      ++running;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    const auto it = by_pid.find(pid);
    if (it == by_pid.end()) continue;
    Member& m = members[it->second];
    by_pid.erase(it);
    --running, ++finished;
    m.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (!o.quiet)
      std::fprintf(stderr, "%s: seed %llu %s (%zu of %zu)\n", program.c_str(), static_cast<unsigned long long>(m.seed),
                   m.status == 0 ? "completed" : m.status == 130 ? "stopped" : "failed", finished, share.size());
  }
}

// The ensemble's file, from its completed members' files.
void write_ensemble(const std::string& program, const SceneOptions& o, const std::string& config,
                    const EnsembleSettings& e, const std::vector<Member>& members, const std::string& ensemble_out) {
  Summary s;
  s.add("members", double(e.members));
  std::vector<std::uint64_t> seeds;  // as integers: a float64 holds seeds only up to 2^53
  for (const Member& m : members) seeds.push_back(m.seed);
  std::map<std::string, std::vector<double>> values;
  for (const Member& m : members) {
    const h5::File f = h5::File::open_read(m.out);
    for (const std::string& name : e.figures) values[name].push_back(figure_of(f, name));
  }
  for (const std::string& name : e.figures) summarize_figure(name, values[name], s);
  s.print(stdout);
  RunOutput out(ensemble_out, RunFiles::new_run_id());
  {
    h5::Handle root = out.group("/");
    h5::set_attribute(root.get(), "program", program);
    h5::set_attribute(root.get(), "engine", o.engine);
    h5::set_attribute(root.get(), "config", config);
    h5::Handle g = out.group("/members");
    h5::write_array(g.get(), "seed", seeds);
    for (const std::string& name : e.figures) h5::write_array(g.get(), dataset_name(name), values[name]);
    std::string list;
    for (const Member& m : members) list += (list.empty() ? "" : "\n") + m.out;
    h5::set_attribute(g.get(), "files", list);
    h5::Handle summary = out.group("/summary");
    s.write(summary.get());
  }
  out.finish();
  std::printf("output: %s\n", ensemble_out.c_str());
}

}  // namespace

int run_ensemble(const std::string& program, const SceneOptions& o, const std::string& config, int argc,
                 char** argv, const EnsembleSettings& e) {
  require(e.members > 0, "--ensemble " + std::to_string(e.members) + " must be positive");
  require(e.jobs >= 0, "--jobs " + std::to_string(e.jobs) + " is negative");
  require(o.seed <= std::numeric_limits<std::uint64_t>::max() - std::uint64_t(e.members - 1),
          "--seed " + std::to_string(o.seed) + " with --ensemble " + std::to_string(e.members) +
              " runs past the last seed, 2^64 - 1");
  require(e.member.empty() || !e.merge, "--member runs one member and --merge none: give one of them");
  if (!e.member.empty()) return run_member(program, o, config, argc, argv, e);
  int rank_argc = argc;
  char** rank_argv = argv;
  Ranks ranks(rank_argc, rank_argv);
  require(ranks.size() == 1 || !e.merge, "--merge runs no member: run it as one process, not under mpirun");
  // Members at once on this rank: its share of --jobs, or of its node's cores.
  const int cores = ranks.cores();
  const int rank_jobs = e.jobs > 0 ? ranks.share_of(e.jobs, "--jobs") : cores;

  // The lead claims the ensemble's file (--check claims nothing) and checks the members;
  // every rank hears the outcome, then runs its share of what is left.
  std::optional<RunFiles> claimed;  // the lead's lock on the ensemble's files while it runs
  std::vector<Member> members;
  std::vector<std::size_t> todo;
  const std::string ensemble_out = RunFiles::resolve(o.out);
  std::string setup_error;
  if (ranks.lead()) {
    try {
      if (!o.check) {
        install_stop_handlers();
        claimed.emplace(RunFiles::claim(o.out, false, o.overwrite));
      }
      plan_members(program, o, config, e, ensemble_out, members, todo);
    } catch (const std::invalid_argument& error) {
      setup_error = error.what();
    }
  }
  setup_error = ranks.share_error(setup_error);
  if (!setup_error.empty()) {
    if (ranks.lead()) throw std::invalid_argument(setup_error);
    return 0;  // the lead says why, and ends with the status (scene_main)
  }
  if (!ranks.lead()) {  // the lead has checked the members' files: a follower only names them
    // The command is accepted: from here on what a follower says is its own.
    Ranks::restore_follower_output();
    install_stop_handlers();
    members.assign(std::size_t(e.members), Member{});
    for (std::size_t k = 0; k < members.size(); ++k)
      members[k] = {.seed = o.seed + k, .out = member_path(ensemble_out, o.seed + k), .pid = -1, .status = -1};
  }
  {
    std::vector<std::int64_t> list(todo.begin(), todo.end());
    list = ranks.share_list(list);
    todo.assign(list.begin(), list.end());
  }
  if (o.check) {
    if (ranks.lead())
      print_checked(program, "an ensemble of " + std::to_string(e.members) + " seeds from " +
                                 std::to_string(o.seed) + ", " + std::to_string(todo.size()) + " to run");
    return 0;
  }
  std::vector<std::size_t> share;  // this rank's: every size()-th member left, from its rank on
  for (std::size_t k = std::size_t(ranks.rank()); k < todo.size(); k += std::size_t(ranks.size()))
    share.push_back(todo[k]);
  const int jobs = std::max(1, std::min(int(share.size()), rank_jobs));
  bool threads_given = false;
  const std::vector<std::string> shared = shared_args(argc, argv, threads_given);
  if (!o.quiet && ranks.lead())
    std::fprintf(stderr, "%s: ensemble of %d seeds from %llu, %zu to run, %d at a time%s\n", program.c_str(),
                 e.members, static_cast<unsigned long long>(o.seed), todo.size(), jobs,
                 ranks.size() > 1 ? (" on rank 0 of " + std::to_string(ranks.size())).c_str() : "");

  try {
    run_members(program, o, members, share, jobs, shared, threads_given, cores,
                [&] { return stop_requested() || (!ranks.lead() && ranks.stop_received()); });
  } catch (const std::exception& error) {
    // Every rank ends through the lead, which waits for each follower's ending.
    if (!ranks.lead()) {
      ranks.send_ending(Ranks::Ending::failed, error.what());
      return 1;
    }
    ranks.wait_for_followers([](const std::vector<double>&) {}, [] { return true; });
    throw;
  }
  int completed = 0, failed = 0, stopped = 0;
  std::string first_failure;
  for (const std::size_t k : share) {
    const int status = members[k].status;
    if (status == 0) ++completed;
    else if (status == 130) ++stopped;
    else if (status > 0) {
      ++failed;
      if (first_failure.empty())
        first_failure = "seed " + std::to_string(members[k].seed) + " failed (exit status " + std::to_string(status) +
                        ")";
    }
  }
  if (!ranks.lead()) {
    ranks.send_ending(failed > 0                            ? Ranks::Ending::failed
                      : completed == int(share.size()) ? Ranks::Ending::complete
                                                            : Ranks::Ending::stopped,
                      first_failure);
    return failed > 0 ? 1 : completed == int(share.size()) ? 0 : 130;
  }
  ranks.wait_for_followers([](const std::vector<double>&) {}, [] { return stop_requested(); });

  // Counted again from the files: the followers' members are known by theirs.
  completed = 0, stopped = 0;
  for (Member& m : members) {
    if (std::filesystem::exists(m.out)) {
      ++completed;
      m.status = 0;
    } else if (std::filesystem::exists(m.out + ".checkpoint")) {
      ++stopped;
    }
  }
  if (!ranks.follower_failure().empty()) ++failed;
  if (completed < e.members) {
    const int waiting = e.members - completed - stopped - failed;
    std::fprintf(stderr, "%s: %d of %d members completed, %d stopped, %d not started, %d failed; %s\n",
                 program.c_str(), completed, e.members, stopped, std::max(0, waiting), failed,
                 failed == 0                          ? "run the same command again to continue"
                 : ranks.follower_failure().empty() ? "see each member's error above"
                                                      : ranks.follower_failure().c_str());
    return failed > 0 ? 1 : 130;
  }
  write_ensemble(program, o, config, e, members, ensemble_out);
  return 0;
}

}  // namespace shaker
