#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "command.hpp"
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
#include "sweep_options.hpp"
#include "sweep_ranks.hpp"

namespace shaker::eos {

namespace {

// --report: the analysis of a sweep's file, printed; the file is opened read-only.
void print_report(const std::string& path, const analysis::LoopSettings& loop) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument("--report " + path + " is not a file");
  const h5::File f = h5::File::open_read(path);
  if (!h5::exists(f.id(), "/points/n0")) throw std::invalid_argument("--report " + path + " holds no sweep's points");
  Summary summary;
  report_analysis(read_results(f.id(), complete_rows(f.id())), loop, nullptr, summary);
  summary.print(stdout);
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
void merge_sweep(const std::string& out, bool overwrite, const std::string& identity, long long parts,
                 const std::vector<SweepPoint>& all, const std::function<double(const SweepPoint&)>& box_density,
                 const analysis::LoopSettings& loop) {
  const std::vector<PointResult> results = merge_parts(out, identity, std::size_t(parts), all, box_density);
  SweepFile file(out, false, overwrite, identity);
  file.add_all(results);
  finish_sweep(file, loop);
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

int eos_command(int argc, char** argv, const std::function<void(const std::string&)>& say_error) {
  const auto say = refusal_sink("shaker-eos", say_error);
  std::optional<Ranks> ranks;
  try {
    ranks.emplace(argc, argv);
  } catch (const std::exception& e) {
    say(e.what());
    return 1;
  }
  // Every rank parses and checks the same command line; the lead alone says what is wrong.
  auto error = [&](const std::string& what, int code) {
    if (ranks->lead()) say(what);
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
  app.add_option("--jobs", s.jobs,
                 "points run at once, each serial, shared over the ranks of an MPI launch (0: the cores, each "
                 "rank its share of its node's)")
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
  std::vector<double> fit_range;
  app.add_option("--fit-range", fit_range,
                 "fit p_xx(n0) only over the densities from LO to HI (every point still runs): whether the loop "
                 "moves when the sweep's far ends are left out")
      ->expected(2)
      ->type_name("LO HI");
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
  if (fit_range.size() == 2) s.loop.fit_n0_min = fit_range[0], s.loop.fit_n0_max = fit_range[1];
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
  int jobs = 1;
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
    // Points at once on this rank: its share of --jobs, or of its node's cores.
    jobs = s.jobs > 0 ? ranks->share_of(s.jobs, "--jobs") : ranks->cores();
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
  if (merge) {
    if (!ranks->lead()) return 0;
    try {
      merge_sweep(o.out, overwrite, identity, parts, all, box_density, s.loop);
      return 0;
    } catch (const std::exception& e) {
      return error(e.what(), 1);
    }
  }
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
    if (!quiet && ranks->lead())
      std::fprintf(stderr, "shaker-eos: %s%zu points (%zu to run), %d at a time%s\n",
                   part ? (part->name() + ": ").c_str() : "", all.size(), todo.size(), jobs,
                   ranks->size() > 1 ? (" on rank 0 of " + std::to_string(ranks->size())).c_str() : "");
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

}  // namespace shaker::eos
