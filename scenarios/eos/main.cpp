// shaker-eos: the equation of state p_xx(n0) of the paper's tall narrow box over lists of
// densities, dissipations and seeds, and its van der Waals analysis: per q, whether
// p_xx(n0) has a loop, its spinodals, Maxwell point and coexisting densities with
// bootstrap errors over the seeds; over q, the critical point.
#include <CLI/CLI.hpp>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

#include "common/array_task.hpp"
#include "common/output_flags.hpp"
#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "common/ranks.hpp"
#include "parts.hpp"
#include "report.hpp"
#include "shaker/io/run_files.hpp"
#include "sweep.hpp"
#include "sweep_file.hpp"

using namespace shaker;
using namespace shaker::eos;

namespace {

struct SweepOptions {
  std::vector<double> n0, q;
  int seeds = 4;
  std::uint64_t first_seed = 1;
  int jobs = 0;  // 0: all cores
  std::string preset;
  analysis::LoopSettings loop;
};

// The presets. "fast": Ly = 50 (the control parameter goes as q (n0 Ly)^2, so q four times
// the paper's sits about as far from the critical point), monotonic and looping q on
// either side of it, the event-driven engine. "paper": the paper's Ly = 100 and q = 0.0032 (monotonic), 0.0070
// (loop) and values between and around them to place the critical point.
void apply_preset(const std::string& name, SweepOptions& s, SceneOptions& o, PointPlan& plan) {
  if (name == "paper") {
    o.ly = 100, o.lx = 20;
    s.q = {0.0032, 0.0045, 0.0055, 0.0062, 0.0070, 0.0085};
    s.n0.clear();
    for (double n = 0.05; n <= 0.3501; n += 0.025) s.n0.push_back(n);
    s.seeds = 6;
    plan.transient_collisions = 500, plan.measured_collisions = 20000, plan.block = 2000, plan.pxx_error = 0;
  } else if (name == "fast") {
    o.ly = 50, o.lx = 20, o.engine = "ed";
    s.q = {0.006, 0.009, 0.0128, 0.018, 0.023, 0.028};
    s.n0.clear();
    for (int k = 1; k <= 16; ++k) s.n0.push_back(0.025 * k);
    s.seeds = 3;
    plan.transient_collisions = 200, plan.measured_collisions = 4000, plan.block = 500, plan.pxx_error = 0;
  } else {
    throw std::invalid_argument("--preset " + name + " is not a preset (fast, paper)");
  }
}

// What identifies a sweep: a resumed one must be the same.
std::string describe(const SweepOptions& s, const SceneOptions& o, const PointPlan& plan) {
  std::ostringstream d;
  d.precision(17);
  d << "engine=" << o.engine << " lx=" << o.lx << " ly=" << o.ly << " tc=" << o.tc << " spc=" << o.steps_per_contact
    << " tc_model=" << o.tc_model_time << " wall=" << o.bottom_wall << " T_wall=" << o.wall_temperature
    << " transient=" << plan.transient_collisions << " collisions=" << plan.measured_collisions
    << " block=" << plan.block << " sample=" << plan.sample_every << " seeds=" << s.first_seed << "+" << s.seeds
    << (o.contact_law == LinearSpringDashpot::name ? "" : " contact=" + o.contact_law);  // older sweeps name none: linear
  if (plan.pxx_error > 0) d << " pxx_error=" << plan.pxx_error << " cap=" << plan.collision_cap();  // older: none
  d << " q=";
  for (double v : s.q) d << v << ",";
  d << " n0=";
  for (double v : s.n0) d << v << ",";
  return d.str();
}

// The analysis flags, checked before any work (a sweep's and --report's alike).
void check_analysis(const analysis::LoopSettings& loop) {
  if (loop.degree < 1 || loop.degree > 20)
    throw std::invalid_argument("--degree " + std::to_string(loop.degree) + " must be from 1 to 20");
  if (!(std::isfinite(loop.significance) && loop.significance > 0))
    throw std::invalid_argument("--significance " + format_number(loop.significance) +
                                " must be a positive number of standard errors");
}

// A list flag's values, distinct: two points the same (or the same as printed, %g) would
// count one state's runs as independent seeds and understate every error.
void check_distinct(const std::vector<double>& values, const char* flag) {
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t j = i + 1; j < values.size(); ++j)
      if (format_number(values[i]) == format_number(values[j]))
        throw std::invalid_argument(std::string(flag) + " " + format_number(values[i]) + " is given twice" +
                                    (values[i] == values[j] ? "" : " (as printed)") +
                                    ": its points would be counted as independent; give each value once");
}

// A sweep's plan and size, before any work.
void check_sweep(const SweepOptions& s, const PointPlan& plan) {
  check_distinct(s.q, "--q");
  check_distinct(s.n0, "--n0");
  if (s.seeds < 2) throw std::invalid_argument("--seeds " + std::to_string(s.seeds) + ": errors need at least 2");
  // The points' columns are float64, in which every whole number up to 2^53 is exact.
  constexpr std::uint64_t exact = std::uint64_t(1) << 53;
  if (s.first_seed > exact - std::uint64_t(s.seeds) + 1)
    throw std::invalid_argument("--first-seed " + std::to_string(s.first_seed) + " with --seeds " +
                                std::to_string(s.seeds) + " passes 2^53 = 9007199254740992, beyond which a sweep's "
                                "file cannot hold a seed exactly");
  const double points = double(s.q.size()) * double(s.n0.size()) * double(s.seeds);
  if (points > 1e6)
    throw std::invalid_argument("--seeds " + std::to_string(s.seeds) + " makes " + format_number(points) +
                                " points over the --q and --n0 lists: at most 1e6");
  if (s.jobs < 0) throw std::invalid_argument("--jobs " + std::to_string(s.jobs) + " must not be negative");
  for (const auto& [v, name] : {std::pair{plan.measured_collisions, "--collisions"}, {plan.block, "--block"}})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(std::string(name) + " " + format_number(v) + " must be finite and positive");
  if (!std::isfinite(plan.pxx_error) || plan.pxx_error < 0 || plan.pxx_error >= 1)
    throw std::invalid_argument("--pxx-error " + format_number(plan.pxx_error) +
                                " must be a share of p_xx in [0, 1) (0: measure --collisions only)");
  if (!std::isfinite(plan.max_collisions) || plan.max_collisions < 0 || plan.max_collisions > 1e12)
    throw std::invalid_argument("--max-collisions " + format_number(plan.max_collisions) +
                                " must be in [0, 1e12] (0: 20 x --collisions)");
  if (plan.pxx_error > 0 && plan.max_collisions > 0 && plan.max_collisions < plan.measured_collisions)
    throw std::invalid_argument("--max-collisions " + format_number(plan.max_collisions) + " is below --collisions " +
                                format_number(plan.measured_collisions) + ", the least a point measures");
  if (!std::isfinite(plan.transient_collisions) || plan.transient_collisions < 0)
    throw std::invalid_argument("--transient " + format_number(plan.transient_collisions) +
                                " must be finite and not negative");
  if (plan.block < plan.sample_every)
    throw std::invalid_argument("--block " + format_number(plan.block) + " is shorter than the sampling interval " +
                                format_number(plan.sample_every) + ": a block would hold no sample");
  // A point measures at least 4 blocks, within its time cap (state_point.cpp).
  const double longest = 1e3 * std::max(1.0, plan.measured_collisions) / 4;
  if (plan.block > longest)
    throw std::invalid_argument("--block " + format_number(plan.block) + " is longer than a point's measurement " +
                                "runs (4 blocks within 1000 time units per collision asked: at most " +
                                format_number(longest) + ")");
}

// --report: the analysis of a sweep's file, printed; the file is opened read-only.
void print_report(const std::string& path, const analysis::LoopSettings& loop) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument("--report " + path + " is not a file");
  const h5::File f = h5::File::open_read(path);
  if (!h5::exists(f.id(), "/points/n0")) throw std::invalid_argument("--report " + path + " holds no sweep's points");
  Summary summary;
  report_analysis(read_results(f.id(), complete_rows(f.id())), loop, nullptr, summary);
  summary.print(stdout);
}

// Runs this rank's share of `todo` (every size-th point from its rank), handing each result
// to the lead. Returns whether every point of the sweep now has a result (on the lead) or
// every point of this share ran (on a follower).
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

// The command that continues a stopped sweep: this one with --resume (a part's run
// continues by itself), less the --max-points that stopped it. A sweep's lists identify
// it, so the hint repeats them.
std::string resume_command(int argc, char** argv, bool part) {
  auto quoted = [](const std::string& a) {
    if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=+,:") ==
                          std::string::npos)
      return a;
    std::string q = "'";
    for (const char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string command = "shaker-eos";
  bool resumed = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.starts_with("--max-points=")) continue;
    if (a == "--max-points") {
      ++k;
      continue;
    }
    resumed = resumed || a == "--resume";
    command += " " + quoted(a);
  }
  return resumed || part ? command : command + " --resume";
}

// A sweep's file once every point is in: the analysis written and printed, the file
// moved onto --out.
void finish_sweep(SweepFile& file, const analysis::LoopSettings& loop) {
  Summary summary;
  report_analysis(file.results(), loop, &file.output(), summary);
  {
    h5::Handle g = file.output().group("/summary");
    summary.write(g.get());
  }
  summary.print(stdout);
  file.finish();
  std::printf("output: %s\n", file.path().c_str());
}

// --merge: the sweep's file from its parts' files, in the sweep's order of points.
int merge_sweep(const std::string& out, bool overwrite, const std::string& identity, long long parts,
                const std::vector<SweepPoint>& all, const std::function<double(const SweepPoint&)>& box_density,
                const analysis::LoopSettings& loop) {
  try {
    const std::vector<PointResult> results = merge_parts(out, identity, std::size_t(parts), all, box_density);
    SweepFile file(out, false, overwrite, identity);
    file.add_all(results);
    finish_sweep(file, loop);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-eos: error: %s\n", e.what());
    return 1;
  }
}

// What --check found: the sweep's size and, split into parts, where they stand.
std::string check_text(const std::vector<SweepPoint>& all, const std::string& identity, const std::string& out,
                       long long parts, const std::optional<SweepPart>& part, bool merge,
                       const std::function<double(const SweepPoint&)>& box_density) {
  if (part)
    return part->name() + ": " + std::to_string(part->points(all).size()) + " points to " + part->path +
           (part->completed() ? ", completed" : part->stopped() ? ", to continue" : "");
  if (merge) {
    merge_parts(out, identity, std::size_t(parts), all, box_density);
    return std::to_string(parts) + " parts completed, " + std::to_string(all.size()) + " points to merge";
  }
  if (parts == 0) return std::to_string(all.size()) + " points";
  int completed = 0, stopped = 0;
  for (std::size_t i = 0; i < std::size_t(parts); ++i) {
    const SweepPart p(i, std::size_t(parts), out, identity);
    if (p.completed()) ++completed;
    else if (p.stopped()) ++stopped;
  }
  return std::to_string(all.size()) + " points in " + std::to_string(parts) + " parts, " + std::to_string(completed) +
         " completed, " + std::to_string(stopped) + " to continue";
}

}  // namespace

int main(int argc, char** argv) {
  std::optional<Ranks> ranks;
  try {
    ranks.emplace(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shaker-eos: error: %s\n", e.what());
    return 1;
  }
  // Every rank parses and checks the same command line; the lead alone says what is wrong.
  auto error = [&](const std::string& what, int code) {
    if (ranks->lead()) std::fprintf(stderr, "shaker-eos: error: %s\n", what.c_str());
    return code;
  };
  SceneOptions o;
  SweepOptions s;
  PointPlan plan;
  bool overwrite = false, resume = false, quiet = false, check = false, merge = false;
  std::size_t max_points = 0;
  long long parts = 0;
  std::string part_spec;
  std::string report;
  CLI::App app("shaker-eos: equation of state p_xx(n0) of the vibrated box and its van der Waals loop", "shaker-eos");
  app.add_option("--n0", s.n0, "densities N / (Lx Ly)");
  app.add_option("--q", s.q, "dissipations (restitution 1 - 2 q)");
  app.add_option("--seeds", s.seeds, "independent runs per point")->capture_default_str();
  app.add_option("--first-seed", s.first_seed, "seed of the first run of each point")
      ->check(uint64_validator())
      ->capture_default_str();
  app.add_option("--jobs", s.jobs, "points run at once by each process, each serial (0: all its cores)")
      ->capture_default_str();
  app.add_option("--preset", s.preset, "fast (Ly = 50, event-driven, minutes) or paper (Ly = 100, the paper's q)");
  add_engine_options(app, o);
  app.add_option("--lx", o.lx, "box width (narrow: no phase separation)")->capture_default_str();
  app.add_option("--ly", o.ly, "box height")->capture_default_str();
  app.add_option("--transient", plan.transient_collisions, "collisions per disk before measuring")
      ->capture_default_str();
  app.add_option("--collisions", plan.measured_collisions, "collisions per disk measured (at least)")
      ->capture_default_str();
  app.add_option("--pxx-error", plan.pxx_error,
                 "precision target: a point measures past --collisions until the standard error of its p_xx over "
                 "its blocks is within this share of p_xx (0: none; the presets measure their fixed counts)")
      ->capture_default_str();
  app.add_option("--max-collisions", plan.max_collisions,
                 "the most collisions per disk a point measures to reach --pxx-error (0: 20 x --collisions)")
      ->capture_default_str();
  app.add_option("--block", plan.block, "time units per block of the within-run error")->capture_default_str();
  app.add_option("--degree", s.loop.degree, "degree of the polynomial fitted to p_xx(n0)")->capture_default_str();
  app.add_option("--significance", s.loop.significance, "standard errors of negative slope that make a loop")
      ->capture_default_str();
  add_output_flags(app, o.out, overwrite, resume, quiet, "sweep")->required(false);
  add_check_flag(app, check);
  app.add_option("--report", report,
                 "analyse the points of a sweep's file (finished, or the .partial of a stopped one) again and print the report, with "
                 "this command's --degree and --significance; the file is not changed")
      ->excludes("--out");
  app.add_option("--max-points", max_points,
                 "stop, as SIGINT would, once this many points have run (0: no limit); continue with --resume")
      ->check(uint64_validator());
  app.add_option("--parts", parts,
                 "split the sweep into this many parts, for a batch job array: each part every K-th point, run "
                 "alone with --part and gathered with --merge");
  app.add_option("--part", part_spec,
                 "run one part of --parts alone, into <out stem>-part<I>of<K>.h5: its index from 0, or slurm for "
                 "$SLURM_ARRAY_TASK_ID; run again, it continues (or ends at once when its part completed)")
      ->needs("--parts");
  app.add_flag("--merge", merge, "write the sweep's file from its --parts completed parts, running no point")
      ->needs("--parts")
      ->excludes("--part");
  try {
    app.parse(argc, argv);
    if (!s.preset.empty()) {
      // The preset's values, then the command line again over them: every flag given
      // overrides the preset.
      apply_preset(s.preset, s, o, plan);
      app.clear();
      app.parse(argc, argv);
    }
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return ranks->lead() ? app.exit(e) : 0;
    return error(e.what(), 2);
  } catch (const std::invalid_argument& e) {
    return error(e.what(), 1);
  }
  if (!report.empty()) {
    if (!ranks->lead()) return 0;
    try {
      check_analysis(s.loop);
      print_report(report, s.loop);
      return 0;
    } catch (const std::exception& e) {
      return error(e.what(), 1);
    }
  }
  std::vector<SweepPoint> all;
  std::string identity;
  std::optional<SweepPart> part;
  try {
    if (o.out.empty()) throw std::invalid_argument("give --out (or --report FILE)");
    if (s.n0.empty() || s.q.empty()) throw std::invalid_argument("give --n0 and --q lists, or a --preset");
    check_sweep(s, plan);
    check_analysis(s.loop);
    o.t_end = 10, o.t_equil = 0, o.sample_every = plan.sample_every, o.rho_every = 10;
    all = sweep_points(s.q, s.n0, s.first_seed, s.seeds);
    for (const SweepPoint& p : all) validate(point_options(o, p));  // every point's box, before any work
    identity = describe(s, o, plan);
    if (app.count("--parts")) {
      check_parts(parts, all.size());
      if (!part_spec.empty()) {
        part.emplace(array_task_index("--part", part_spec, std::size_t(parts), "the sweep's last part", "--parts"),
                     std::size_t(parts), o.out, identity);
        RunFiles::check_name_length(part->path, "--out " + o.out);
      } else if (!merge && !check) {
        throw std::invalid_argument("--parts " + std::to_string(parts) +
                                    " needs --part I (one part's run) or --merge (the parts into the sweep's file)");
      }
    }
  } catch (const std::exception& e) {
    return error(e.what(), 1);
  }
  auto box_density = [&](const SweepPoint& p) { return point_options(o, p).density(); };
  if (check) {
    if (!ranks->lead()) return 0;
    try {
      print_checked("shaker-eos", check_text(all, identity, o.out, parts, part, merge, box_density));
      return 0;
    } catch (const std::exception& e) {
      return error(e.what(), 1);
    }
  }
  if (merge) return ranks->lead() ? merge_sweep(o.out, overwrite, identity, parts, all, box_density, s.loop) : 0;
  if (part) {
    try {
      if (part->completed() && !overwrite) {  // a task run again (a requeue) finds its work done
        if (!quiet && ranks->lead())
          std::fprintf(stderr, "shaker-eos: %s completed before: %s\n", part->name().c_str(), part->path.c_str());
        return 0;
      }
    } catch (const std::exception& e) {
      return error(e.what(), 1);
    }
    resume = resume || (part->stopped() && !overwrite);
    all = part->points(all);
    o.out = part->path;
    identity = part->identity;
  }

  install_stop_handlers();  // before any file exists, as in every scene
  // The lead claims the files and finds the points left to do; every rank hears the
  // outcome, then runs its share.
  std::optional<SweepFile> file;
  std::vector<std::int64_t> todo_index;
  std::string setup_error;
  if (ranks->lead()) {
    try {
      file.emplace(o.out, resume, overwrite, identity);
      for (std::size_t k = 0; k < all.size(); ++k)
        if (!file->has(all[k], box_density(all[k]))) todo_index.push_back(std::int64_t(k));
    } catch (const std::exception& e) {
      setup_error = e.what();
      file.reset();
    }
  }
  try {
    setup_error = ranks->share_error(setup_error);
    if (!setup_error.empty()) return error(setup_error, 1);
    todo_index = ranks->share_list(todo_index);
    std::vector<SweepPoint> todo;
    for (const std::int64_t k : todo_index) todo.push_back(all[std::size_t(k)]);
    const int jobs = s.jobs > 0 ? s.jobs : tbb::info::default_concurrency();
    if (!quiet && ranks->lead())
      std::fprintf(stderr, "shaker-eos: %s%zu points (%zu to run) on %d rank%s of %d jobs\n",
                   part ? (part->name() + ": ").c_str() : "", all.size(), todo.size(), ranks->size(),
                   ranks->size() == 1 ? "" : "s", jobs);
    const bool complete = run_share(*ranks, file ? &*file : nullptr, o, plan, todo, jobs, max_points, quiet);
    if (!ranks->lead()) return complete ? 0 : 130;
    if (!complete) {
      std::fprintf(stderr, "shaker-eos: stopped with %zu of %zu points; continue with: %s\n", file->results().size(),
                   all.size(), resume_command(argc, argv, part.has_value()).c_str());
      return 130;
    }
    if (part) {  // a part's points are not a sweep's to analyse: --merge does, with all of them
      file->finish();
      std::printf("%s completed: %zu points\noutput: %s\n", part->name().c_str(), all.size(), file->path().c_str());
      return 0;
    }
    finish_sweep(*file, s.loop);
    return 0;
  } catch (const std::exception& e) {
    return error(e.what(), 1);
  }
}
