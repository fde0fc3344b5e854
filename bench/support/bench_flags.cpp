#include "support/bench_flags.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace shaker::bench {

namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A list flag takes any number of values; a one-value flag exactly one, and shows its
// default as a number rather than a list.
template <class T>
void add(CLI::App& app, const char* name, std::vector<T>& values, BenchFlags::Count count, const std::string& help) {
  CLI::Option* o = app.add_option(name, values, help);
  if (count == BenchFlags::one)
    o->expected(1)->default_str(values.empty() ? std::string() : CLI::detail::to_string(values.front()));
  else
    o->capture_default_str();
}

// One line "<program>: <message>" on stderr, and the exit status of a bad flag.
int bad_flag(const CLI::App& app, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), message.c_str());
  return 2;
}

}  // namespace

void BenchFlags::add_to(CLI::App& app) {
  if (takes.n != absent) {
    std::string help = takes.n == one ? "particle count" : "particle counts";
    if (n_multiple_of > 1) help += ", multiples of " + std::to_string(n_multiple_of);
    help += " (Lx = N / (n0 Ly)";
    if (takes.n0 == absent) help += ", n0 = " + str(n0.front());
    add(app, "--n", n, takes.n, help + ")");
  }
  if (takes.n0 != absent)
    add(app, "--n0", n0, takes.n0, takes.n0 == one ? "global density N / (Lx Ly)" : "global densities N / (Lx Ly)");
  if (takes.threads != absent)
    add(app, "--threads", threads, takes.threads,
        !threads_help.empty() ? threads_help : takes.threads == one ? "threads" : "thread counts");
  if (takes.particle_steps)
    app.add_option("--particle-steps", particle_steps, "work per measurement (steps = this / N)")
        ->capture_default_str();
  app.add_option("--repeat", repeat, "repeats; medians are reported")->capture_default_str();
  app.add_option("--t-relax", t_relax, "relaxation of the starting state, from the lattice start")
      ->capture_default_str();
  if (takes.contact) {
    app.add_option("--tc", tc, "contact time t_c")->capture_default_str();
    app.add_option("--steps-per-contact", steps_per_contact, "t_c / dt")->capture_default_str();
    app.add_option("--skin", skin, "Verlet skin")->capture_default_str();
  }
  if (takes.cache) app.add_option("--cache", cache, "directory keeping relaxed starting states between runs");
  app.add_option("--json", json, "write the results as a JSON report to this file");
}

std::optional<std::string> BenchFlags::error() const {
  if (takes.n != absent)
    for (const std::size_t v : n) {
      if (v == 0) return "--n 0 must be positive";
      if (v % n_multiple_of)
        return "--n " + std::to_string(v) + " is not a multiple of " + std::to_string(n_multiple_of);
    }
  if (takes.n0 != absent)
    for (const double v : n0)
      if (!(v > 0 && std::isfinite(v))) return "--n0 " + str(v) + " must be a positive number";
  if (takes.threads != absent)
    for (const int v : threads)
      if (v < 1) return "--threads " + std::to_string(v) + " must be at least 1";
  if (takes.particle_steps && !(particle_steps > 0 && std::isfinite(particle_steps)))
    return "--particle-steps " + str(particle_steps) + " must be a positive number";
  if (repeat < 1) return "--repeat " + std::to_string(repeat) + " must be at least 1";
  if (!(t_relax > 0 && std::isfinite(t_relax))) return "--t-relax " + str(t_relax) + " must be a positive number";
  if (takes.contact) {
    if (!(tc > 0 && std::isfinite(tc))) return "--tc " + str(tc) + " must be a positive number";
    if (!(steps_per_contact > 0 && std::isfinite(steps_per_contact)))
      return "--steps-per-contact " + str(steps_per_contact) + " must be a positive number";
    if (!(skin >= 0 && std::isfinite(skin))) return "--skin " + str(skin) + " must be a finite number >= 0";
  }
  return std::nullopt;
}

std::optional<int> parse_bench_flags(CLI::App& app, const BenchFlags& flags, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    return bad_flag(app, e.what());
  }
  if (const auto message = flags.error()) return bad_flag(app, *message);
  return std::nullopt;
}

}  // namespace shaker::bench
