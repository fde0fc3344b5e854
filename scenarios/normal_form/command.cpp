#include <CLI/CLI.hpp>
#include <xxhash.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "common/output_flags.hpp"
#include "common/run_scene.hpp"
#include "common/scene_options.hpp"
#include "finite_rates.hpp"
#include "shaker/continuum/normal_form.hpp"
#include "shaker/continuum/normal_form_diagnostics.hpp"
#include "shaker/continuum/normal_form_initial.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/util/build_info.hpp"

namespace shaker::continuum {

namespace {

constexpr const char* program = "shaker-normal-form";

struct Options {
  std::string preset;
  double eps = -6.6e-4, nu = 2, length = 5400;
  std::size_t points = 1024;
  double dt = 2, t_end = 3.5e5;
  double mean = 0, noise = 1e-3;
  std::uint64_t seed = 1;
  std::vector<double> perturbation;  // depth, width; empty: none
  double sample_every = 500;
  bool overwrite = false, quiet = false;
  double checkpoint_every = 600;  // wall seconds
  std::optional<double> stop_at;

  NormalFormParameters parameters() const {
    return {.eps = eps, .nu = nu, .length = length, .points = points, .dt = dt};
  }
  InitialProfile profile() const {
    return {.mean = mean,
            .noise = noise,
            .seed = seed,
            .depth = perturbation.empty() ? 0 : perturbation[0],
            .width = perturbation.empty() ? 0 : perturbation[1]};
  }
};

// The paper's runs (PRL 89, 044301, Figs. 3 and 4, bottom): eps = -6.6e-4, nu = 2,
// L = 5400, t = 3.5e5.
void apply_preset(Options& o, const std::string& name) {
  o.preset = name;
  o.eps = -6.6e-4;
  o.nu = 2;
  o.length = 5400;
  o.points = 1024;
  o.dt = 2;
  o.t_end = 3.5e5;
  o.sample_every = 500;
  if (name == "paper-bubble") {
    // Fig. 3: u = 1.4e-2, just inside the spinodal 1.48e-2, where noise grows at most at
    // 1.7e-5 (six e-foldings in the whole run); a finite dip nucleates one bubble.
    o.mean = 1.4e-2;
    o.noise = 0;
    o.perturbation = {0.04, 100};
  } else if (name == "paper-coarsening") {
    // Fig. 4: u = 7.4e-3, deep in the spinodal: small noise separates into many bubbles.
    o.mean = 7.4e-3;
    o.noise = 1e-3;
    o.perturbation.clear();
  }
}

// --out and --resume are held where parse_scene_options looks for them (it continues a
// stopped run's flags from its checkpoint).
void declare(CLI::App& app, Options& o, SceneOptions& files) {
  app.description(std::string(program) +
                  ": the van der Waals normal form d_tt u = d_xx (eps u + u^3 - d_xx u + nu d_t u), periodic "
                  "(Argentina, Clerc & Soto, PRL 89, 044301, Eq. 4)");
  app.name(program);
  app.set_config("--config", "", "read flags from a TOML/INI file (key = value, keys as the long flags)")
      ->check(config_file_validator());
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--preset", o.preset,
                 "paper-bubble (Fig. 3: mean 1.4e-2 and a dip: one bubble) or paper-coarsening (Fig. 4: mean 7.4e-3 "
                 "and noise: coarsening bubbles); flags given as well override it")
      ->check(CLI::IsMember({"paper-bubble", "paper-coarsening"}));
  app.add_option("--eps", o.eps, "control parameter eps (< 0: two phases, u = +- sqrt(-eps))")->capture_default_str();
  app.add_option("--nu", o.nu, "viscosity nu (>= 0)")->capture_default_str();
  app.add_option("--length", o.length, "length L of the periodic domain")->capture_default_str();
  app.add_option("--points", o.points, "grid points (even); modes |n| < points / 2 are kept")
      ->check(uint64_validator())
      ->capture_default_str();
  app.add_option("--dt", o.dt, "time step (refused beyond the scheme's stability limit)")->capture_default_str();
  app.add_option("--t-end", o.t_end, "time to reach (the first step at or after it)")->capture_default_str();
  app.add_option("--mean", o.mean, "mean of u (conserved)")->capture_default_str();
  app.add_option("--noise", o.noise, "initial noise: each grid value + uniform in [-noise, noise]")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed of the noise, 0 to 2^64 - 1")
      ->check(uint64_validator())
      ->capture_default_str();
  app.add_option("--perturbation", o.perturbation,
                 "DEPTH WIDTH: a Gaussian dip of u, depth DEPTH at x = L / 2, standard deviation WIDTH, its mean "
                 "removed (default: none)")
      ->expected(2);
  app.add_option("--sample-every", o.sample_every, "interval of the samples (u, j rows, H, bubbles)")
      ->capture_default_str();
  add_output_flags(app, files.out, o.overwrite, files.resume, o.quiet, "run");
  add_check_flag(app, files.check);
  app.add_option("--checkpoint-every", o.checkpoint_every, "wall seconds between checkpoints (0: only when stopped)")
      ->capture_default_str();
  app.add_option("--stop-at", o.stop_at,
                 "stop at this simulated time as SIGINT would (checkpoint, exit status 130), to continue with --resume");
}

std::string str(double v) { return format_number(v); }

void validate(const Options& o) {
  for (const auto& [v, flag] : {std::pair{o.eps, "--eps"}, {o.nu, "--nu"}, {o.length, "--length"}, {o.dt, "--dt"},
                                {o.t_end, "--t-end"}, {o.mean, "--mean"}, {o.noise, "--noise"},
                                {o.sample_every, "--sample-every"}, {o.checkpoint_every, "--checkpoint-every"}})
    require(std::isfinite(v), std::string(flag) + " " + str(v) + " is not a finite number");
  for (const double v : o.perturbation)
    require(std::isfinite(v), "--perturbation " + str(v) + " is not a finite number");
  if (o.stop_at) require(std::isfinite(*o.stop_at) && *o.stop_at > 0, "--stop-at " + str(*o.stop_at) + " must be positive");
  require(o.checkpoint_every >= 0, "--checkpoint-every " + str(o.checkpoint_every) + " is negative");
  require(o.nu >= 0, "--nu " + str(o.nu) + " must not be negative");
  require(o.length > 0, "--length " + str(o.length) + " must be positive");
  require(o.points >= 8 && o.points % 2 == 0 && o.points <= (std::size_t(1) << 24),
          "--points " + std::to_string(o.points) + " must be even, from 8 to 2^24");
  require(o.dt > 0, "--dt " + str(o.dt) + " must be positive");
  require(o.t_end > 0, "--t-end " + str(o.t_end) + " must be positive");
  require(o.t_end / o.dt < 1e13, "--t-end " + str(o.t_end) + " needs more than 1e13 steps of --dt " + str(o.dt));
  require(o.noise >= 0, "--noise " + str(o.noise) + " must not be negative");
  // u^3 and d_xxxx u must stay finite: |u| below 1e100, and the shortest wave's k^4 below
  // 1e300.
  for (const auto& [v, flag] : {std::pair{o.mean, "--mean"}, {o.noise, "--noise"},
                                {o.perturbation.empty() ? 0.0 : o.perturbation[0], "--perturbation depth"}})
    require(std::abs(v) <= 1e100, std::string(flag) + " " + str(v) + " is beyond 1e100: u^3 would overflow");
  require_finite_rates(o.parameters());
  if (!o.perturbation.empty())
    require(o.perturbation[1] > 0, "--perturbation width " + str(o.perturbation[1]) + " must be positive");
  require(o.sample_every >= o.dt,
          "--sample-every " + str(o.sample_every) + " is shorter than the time step --dt " + str(o.dt));
  const double rows = std::floor(o.t_end / o.sample_every) + 2;
  require(rows * double(o.points) * 16 < 1e11, "--sample-every " + str(o.sample_every) + " writes " + str(rows) +
                                                   " rows of " + std::to_string(o.points) +
                                                   " points of u and j, over 100 GB: raise it");
}

// The step's stability at the amplitude the run starts at, or separates to (normal_form.hpp),
// as a refusal that names the flags.
void check_time_step(const Options& o, const std::vector<double>& u0) {
  const NormalFormParameters p = o.parameters();
  const double amplitude = checked_amplitude(p, u0);
  const StabilityCheck s = check_stability(p, etd2_propagators(p), amplitude);
  if (s.stable) return;
  const double limit = stable_time_step_limit(p, amplitude);
  if (limit == 0)
    throw std::invalid_argument("--dt " + str(o.dt) + ": no step down to " + str(o.dt * 1e-30) +
                                " is stable at --eps " + str(o.eps) + " --nu " + str(o.nu) + " --points " +
                                std::to_string(o.points) + " --length " + str(o.length) + " for |u| up to " +
                                str(amplitude) + ": these values are beyond what the scheme can integrate");
  throw std::invalid_argument("--dt " + str(o.dt) + " is beyond the stability limit " + str(limit) +
                              " of the scheme at --eps " + str(o.eps) + " --nu " + str(o.nu) + " --points " +
                              std::to_string(o.points) + " --length " + str(o.length) + " for |u| up to " +
                              str(amplitude) + " (mode k = " + str(s.worst_wavenumber) + " would grow by " +
                              str(s.worst_amplification) + " per step): lower --dt");
}

std::string hex(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

void record(RunOutput& out, const Options& o, const std::string& config, double dt_limit, double amplitude) {
  h5::Handle root = out.group("/");
  h5::set_attribute(root.get(), "program", std::string(program));
  h5::set_attribute(root.get(), "version", std::string(build_version()));
  h5::set_attribute(root.get(), "git_commit", std::string(build_commit()));
  h5::set_attribute(root.get(), "compiler", std::string(build_compiler()));
  h5::set_attribute(root.get(), "engine", std::string("normal-form"));
  h5::set_attribute(root.get(), "config", config);
  h5::Handle p = out.group("/parameters");
  h5::set_attribute(p.get(), "preset", o.preset);
  h5::set_attribute(p.get(), "eps", o.eps);
  h5::set_attribute(p.get(), "nu", o.nu);
  h5::set_attribute(p.get(), "length", o.length);
  h5::set_attribute(p.get(), "points", static_cast<std::int64_t>(o.points));
  h5::set_attribute(p.get(), "dx", o.parameters().dx());
  h5::set_attribute(p.get(), "dt", o.dt);
  h5::set_attribute(p.get(), "dt_stability_limit", dt_limit);
  h5::set_attribute(p.get(), "checked_amplitude", amplitude);
  h5::set_attribute(p.get(), "t_end", o.t_end);
  h5::set_attribute(p.get(), "mean", o.mean);
  h5::set_attribute(p.get(), "noise", o.noise);
  h5::set_attribute(p.get(), "seed", static_cast<std::int64_t>(o.seed));
  h5::set_attribute(p.get(), "perturbation_depth", o.profile().depth);
  h5::set_attribute(p.get(), "perturbation_width", o.profile().width);
  h5::set_attribute(p.get(), "sample_every", o.sample_every);
  h5::set_attribute(p.get(), "bubble_threshold", std::sqrt(std::abs(o.eps)) / 2);
  std::vector<double> x(o.points);
  for (std::size_t m = 0; m < o.points; ++m) x[m] = double(m) * o.parameters().dx();
  h5::Handle g = out.group("/u_xt");
  if (!h5::exists(g.get(), "x")) h5::write_array(g.get(), "x", x);
  out.flush();
}

struct Tally {
  double h_start = 0, h_end = 0, largest_rise = 0;  // rise: of H between samples
  double u_min = 0, u_max = 0;
  std::size_t bubbles = 0, samples = 0;
  double amplitude_ok = 0;  // |u| up to this is known stable at this step
  std::uint64_t next = 1;   // the next sample is due at next * sample_every
};

// The checkpoint: the spectra and step count under /engine, the tallies under /observers.
void save_checkpoint(const std::string& config, const NormalFormSolver& solver, const Tally& tally, RunOutput& out) {
  out.keep_for_checkpoint();
  const std::string run_id = out.run_id();
  write_checkpoint(checkpoint_path_for(out.path()), config, out.row_counts(), [&](hid_t file) {
    h5::Handle root = h5::group(file, "/");
    h5::set_attribute(root.get(), "run_id", run_id);
    h5::Handle e = h5::group(file, "/engine");
    h5::set_attribute(e.get(), "steps", static_cast<std::int64_t>(solver.steps()));
    auto write = [&](const char* name, const NormalFormSolver::Spectrum& hat) {
      std::vector<double> re(hat.size()), im(hat.size());
      for (std::size_t n = 0; n < hat.size(); ++n) {
        re[n] = hat[n].real();
        im[n] = hat[n].imag();
      }
      h5::write_array(e.get(), std::string(name) + "_re", re);
      h5::write_array(e.get(), std::string(name) + "_im", im);
    };
    write("u_hat", solver.u_hat());
    write("w_hat", solver.w_hat());
    h5::Handle t = h5::group(file, "/observers/normal_form");
    for (const auto& [name, v] : {std::pair{"h_start", tally.h_start}, {"h_end", tally.h_end},
                                  {"largest_rise", tally.largest_rise}, {"u_min", tally.u_min}, {"u_max", tally.u_max},
                                  {"amplitude_ok", tally.amplitude_ok}})
      h5::set_attribute(t.get(), name, v);
    h5::set_attribute(t.get(), "bubbles", static_cast<std::int64_t>(tally.bubbles));
    h5::set_attribute(t.get(), "samples", static_cast<std::int64_t>(tally.samples));
    h5::set_attribute(t.get(), "next", static_cast<std::int64_t>(tally.next));
  });
}

// Loads a checkpoint into `solver` and `tally`; the output is cut back to its rows.
void load_checkpoint(const RunFiles& files, RunOutput& out, NormalFormSolver& solver, Tally& tally) {
  const LoadedCheckpoint saved = read_checkpoint(files.checkpoint());
  const std::string where = "damaged checkpoint " + files.checkpoint() + ": ";
  h5::Handle root = h5::group(saved.file.id(), "/");
  const std::string saved_id =
      h5::has_attribute(root.get(), "run_id") ? h5::read_string_attribute(root.get(), "run_id") : std::string();
  if (saved_id != out.run_id())
    throw std::invalid_argument("--resume: " + files.checkpoint() + " (run " + saved_id + ") and " + files.partial() +
                                " (run " + out.run_id() + ") belong to different runs");
  try {
    h5::Handle e = h5::open_group(saved.file.id(), "/engine");
    const std::size_t kept = solver.parameters().points / 2;
    auto read = [&](const char* name) {
      const std::vector<double> re = h5::read_doubles(e.get(), std::string(name) + "_re", kept);
      const std::vector<double> im = h5::read_doubles(e.get(), std::string(name) + "_im", kept);
      NormalFormSolver::Spectrum hat(kept);
      for (std::size_t n = 0; n < kept; ++n) hat[n] = {re[n], im[n]};
      return hat;
    };
    solver.restore(read("u_hat"), read("w_hat"), read_count_attribute(e.get(), "steps"));
    h5::Handle t = h5::open_group(saved.file.id(), "/observers/normal_form");
    tally.h_start = read_finite_attribute(t.get(), "h_start");
    tally.h_end = read_finite_attribute(t.get(), "h_end");
    tally.largest_rise = read_finite_attribute(t.get(), "largest_rise");
    tally.u_min = read_finite_attribute(t.get(), "u_min");
    tally.u_max = read_finite_attribute(t.get(), "u_max");
    tally.amplitude_ok = read_finite_attribute(t.get(), "amplitude_ok");
    tally.bubbles = read_count_attribute(t.get(), "bubbles");
    tally.samples = read_count_attribute(t.get(), "samples");
    tally.next = read_count_attribute(t.get(), "next");
  } catch (const std::exception& e) {
    throw std::runtime_error(where + e.what());
  }
  out.truncate(saved.output_rows);
}

using Say = std::function<void(const std::string&)>;

int run(const Options& o, const SceneOptions& where, const std::string& config, const Say& say) {
  if (where.check) {
    const NormalFormParameters p = o.parameters();
    check_time_step(o, initial_u(p, o.profile()));
    print_checked(program, std::to_string(p.points) + " points over " + str(p.length) + ", dt " + str(p.dt) +
                               ", to t = " + str(o.t_end));
    return 0;
  }
  // Before any file exists: a signal that comes once the .partial is there is a stop.
  install_stop_handlers();
  const RunFiles files = RunFiles::claim(where.out, where.resume, o.overwrite);
  const NormalFormParameters p = o.parameters();
  const std::vector<double> u0 = initial_u(p, o.profile()), j0(p.points, 0.0);
  check_time_step(o, u0);
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };
  NormalFormSolver solver(p, u0, j0);
  const double dt_limit = stable_time_step_limit(p, solver.checked_amplitude());
  Tally tally;
  tally.amplitude_ok = solver.checked_amplitude() / 1.25;
  std::unique_ptr<RunOutput> out;
  if (where.resume) {
    out = RunOutput::resume(files.out());
    load_checkpoint(files, *out, solver, tally);
    if (solver.time() >= o.t_end * (1 - 1e-12))
      throw std::invalid_argument("--t-end " + str(o.t_end) + " is not after the stopped run's time " +
                                  str(solver.time()));
  } else {
    out = std::make_unique<RunOutput>(files.out(), RunFiles::new_run_id());
  }
  record(*out, o, config, dt_limit, solver.checked_amplitude());

  const std::uint64_t total_steps = static_cast<std::uint64_t>(std::ceil(o.t_end / o.dt - 1e-9));
  auto sample = [&] {
    const std::vector<double> u = solver.u(), j = solver.j();
    const FieldRange r = field_range(u);
    const double h = solver.lyapunov();
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || !std::isfinite(h))
      throw std::runtime_error("the state is not finite at t = " + str(solver.time()));
    const double reach = std::max(std::abs(r.min), std::abs(r.max));
    if (reach > tally.amplitude_ok) {
      // Past the amplitude the step was checked at: check it again there.
      const StabilityCheck s = solver.stability_at(1.25 * reach);
      if (!s.stable)
        throw std::runtime_error("|u| reached " + str(reach) + " at t = " + str(solver.time()) + ", where --dt " +
                                 str(o.dt) + " is beyond the stability limit " +
                                 str(stable_time_step_limit(p, 1.25 * reach)) + ": lower --dt");
      tally.amplitude_ok = reach;
    }
    tally.bubbles = count_bubbles(u, o.mean, o.eps);
    tally.u_min = r.min;
    tally.u_max = r.max;
    if (tally.samples == 0) tally.h_start = h;
    else tally.largest_rise = std::max(tally.largest_rise, h - tally.h_end);
    tally.h_end = h;
    ++tally.samples;
    out->append_row("/u_xt/u", u);
    out->append_row("/u_xt/j", j);
    out->append("/u_xt/time", solver.time());
    out->append("time", solver.time());
    out->append("h", h);
    out->append("dissipation", solver.dissipation());
    out->append("bubbles", double(tally.bubbles));
    out->append("u_min", r.min);
    out->append("u_max", r.max);
    out->flush_if_due();
  };

  Summary summary;
  auto summarize = [&] {
    summary = {};
    const std::vector<double> u = solver.u(), j = solver.j();
    std::uint64_t digest = XXH64(u.data(), u.size() * sizeof(double), 0);
    digest = XXH64(j.data(), j.size() * sizeof(double), digest);
    const double seconds = wall();
    summary.add("simulated time", solver.time());
    summary.add("steps", double(solver.steps()));
    summary.add("bubbles", double(tally.bubbles));
    summary.add("u min", tally.u_min);
    summary.add("u max", tally.u_max);
    summary.add("mean u", solver.mean_u());
    summary.add("H start", tally.h_start);
    summary.add("H end", tally.h_end);
    summary.add("H largest rise", tally.largest_rise);
    summary.add("dt stability limit", dt_limit);
    summary.add("wall seconds", seconds);
    summary.add("steps/s", seconds > 0 ? double(solver.steps()) / seconds : 0);
    summary.add("state digest", hex(digest));
  };

  const double stop_at =
      o.stop_at && *o.stop_at > solver.time() ? *o.stop_at : std::numeric_limits<double>::infinity();
  double checkpoint_time = where.resume ? solver.time() : -1;
  auto checkpoint = [&] {
    save_checkpoint(config, solver, tally, *out);
    checkpoint_time = solver.time();
  };
  std::string error;
  bool stopped = false;
  try {
    if (!where.resume) sample();
    double last_progress = 0, last_checkpoint = 0;
    while (solver.steps() < total_steps) {
      if (solver.time() >= stop_at * (1 - 1e-12) || stop_requested()) {
        stopped = true;
        break;
      }
      solver.step();
      const bool last = solver.steps() == total_steps;
      if (solver.time() >= double(tally.next) * o.sample_every * (1 - 1e-12) || last) {
        sample();
        while (double(tally.next) * o.sample_every <= solver.time() * (1 + 1e-12)) ++tally.next;
        if (!o.quiet && wall() - last_progress >= 10) {
          last_progress = wall();
          std::fprintf(stderr, "t = %.6g / %.6g (%.1f%%)  bubbles %zu  H %.6g\n", solver.time(), o.t_end,
                       100 * solver.time() / o.t_end, tally.bubbles, tally.h_end);
        }
      }
      if (o.checkpoint_every > 0 && solver.steps() % 256 == 0 && wall() - last_checkpoint >= o.checkpoint_every) {
        checkpoint();
        last_checkpoint = wall();
      }
    }
    summarize();
    if (stopped) {
      checkpoint();
    } else {
      {
        h5::Handle s = out->group("/summary");
        summary.write(s.get());
      }
      out->finish();
    }
  } catch (const std::exception& e) {
    error = e.what();
    summarize();
  }
  summary.print(stdout);
  std::fflush(stdout);
  if (error.empty() && stopped) {
    std::fprintf(stderr, "%s: stopped at t = %g; continue with: %s --out %s --resume\n", program, solver.time(),
                 program, where.out.c_str());
    return 130;
  }
  if (error.empty()) {
    std::filesystem::remove(files.checkpoint());
    std::printf("output: %s\n", files.out().c_str());
    return 0;
  }
  if (checkpoint_time >= 0) {
    say(error + " (the checkpoint at t = " + format_number(checkpoint_time) + " is kept: " + program + " --out " +
        where.out + " --resume)");
    return 1;
  }
  out.reset();
  std::error_code ec;
  std::filesystem::rename(files.partial(), files.out() + ".failed", ec);
  say(error + " (no checkpoint yet; what was written is in " + files.out() + ".failed)");
  return 1;
}

}  // namespace

int normal_form_command(int argc, char** argv, const std::function<void(const std::string&)>& say_error) {
  const Say say = refusal_sink(program, say_error);
  Options o;
  SceneOptions where;  // --out and --resume
  std::string config;
  auto declare_o = [&](CLI::App& app) { declare(app, o, where); };
  try {
    if (auto code = read_scene_options(declare_o, argc, argv, where, config)) return *code;
    if (!o.preset.empty()) {
      // Parse again on top of the preset, so that flags given with it override it.
      const std::string preset = o.preset;
      o = Options{};
      apply_preset(o, preset);
      where = SceneOptions{};
      if (auto code = read_scene_options(declare_o, argc, argv, where, config)) return *code;
    }
  } catch (const FlagsRefused& e) {
    say(e.what());
    return e.status;
  }
  try {
    validate(o);
    return run(o, where, config, say);
  } catch (const std::exception& e) {
    say(e.what());
    return 1;
  }
}

}  // namespace shaker::continuum
