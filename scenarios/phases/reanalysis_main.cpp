// shaker-phases: the phase observer run again over a finished run's stored rho(x, t)
// (/rho_xt), so that the phases can be looked at with another threshold, smoothing or
// persistence without running the gas again. Its defaults are the --phase-* settings the
// run recorded, so that with no flag it gives the run's own phases back (to round-off:
// the stored rows are summed into the observer's bins); a flag changes one setting. The
// run's file is only read; the result goes to --out. The rows are taken in the gas's
// frame, as online, from the run's momentum series; on a table tilted along x, where that
// frame moves, the stored rows are shifted into it by interpolation, so the figures agree
// with the run's to the binning rather than to round-off.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "common/output_flags.hpp"
#include "common/scene_options.hpp"
#include "phase_flags.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/phase_observer.hpp"

using namespace shaker;

namespace {

constexpr const char* program = "shaker-phases";

// key -> value of a run's recorded config (key=value lines; empty values left out).
std::map<std::string, std::string> config_values(const std::string& config) {
  std::map<std::string, std::string> values;
  std::istringstream in(config);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq + 1 == line.size() || line.substr(eq + 1) == "\"\"") continue;
    values[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return values;
}

double recorded_number(const std::string& run, const std::string& key, const std::string& value) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  require(used == value.size(), run + ": the recorded " + key + " '" + value + "' is not a number");
  return v;
}

// A run's sample times: finite and increasing, or the file is damaged.
void require_increasing(const std::vector<double>& times, const std::string& name) {
  for (std::size_t k = 0; k < times.size(); ++k)
    require(std::isfinite(times[k]) && (k == 0 || times[k] > times[k - 1]),
            name + " is not a series of increasing times (row " + std::to_string(k) + ": " + format_number(times[k]) +
                "): the file is damaged");
}

// The gas's mean x velocity at time t from the run's momentum series (per disk, linear
// between samples; the run samples it at every field time); 0 for a run without one.
class MeanFlow {
 public:
  MeanFlow(hid_t file, double disks) {
    if (!h5::exists(file, "/timeseries/momentum_x") || !h5::exists(file, "/timeseries/time") || !(disks > 0)) return;
    times_ = h5::read_doubles(file, "/timeseries/time");
    momentum_ = h5::read_doubles(file, "/timeseries/momentum_x", times_.size());
    require_increasing(times_, "/timeseries/time");
    for (std::size_t k = 0; k < momentum_.size(); ++k)
      require(std::isfinite(momentum_[k]),
              "/timeseries/momentum_x holds " + format_number(momentum_[k]) + " at row " + std::to_string(k));
    for (double& p : momentum_) p /= disks;
  }
  double at(double t) const {
    if (times_.empty()) return 0;
    const auto above = std::lower_bound(times_.begin(), times_.end(), t);
    if (above == times_.end()) return momentum_.back();
    const std::size_t k = std::size_t(above - times_.begin());
    if (*above == t || k == 0) return momentum_[k];
    const double w = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
    return momentum_[k - 1] + w * (momentum_[k] - momentum_[k - 1]);
  }

 private:
  std::vector<double> times_, momentum_;
};

// The row as a frame moved by `shift` bins along x sees it: bin j of the result covers
// [j + shift, j + shift + 1) of the row (periodic), the density taken as uniform in each
// of the row's bins. Unchanged for a shift of 0 (the flat table).
std::vector<double> in_frame(std::span<const double> row, double shift) {
  const std::size_t n = row.size();
  const double whole = std::floor(shift), part = shift - whole;
  const auto first = std::size_t(std::fmod(std::fmod(whole, double(n)) + double(n), double(n)));
  std::vector<double> out(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = (j + first) % n;
    out[j] = part == 0 ? row[k] : (1 - part) * row[k] + part * row[(k + 1) % n];
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string run, out;
  bool overwrite = false, resume = false, quiet = false, check = false;
  PhaseSettings phases;
  CLI::App app(std::string(program) +
                   ": the phases of a finished run found again from its stored rho(x, t), with the run's --phase-* "
                   "settings unless a flag changes one",
               program);
  app.add_option("run", run, "the run's HDF5 file")->required();
  add_output_flags(app, out, overwrite, resume, quiet, "analysis");
  add_check_flag(app, check);
  declare_phase_flags(app, phases);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  }
  try {
    require(!resume, "--resume: an analysis is not stopped part way; run it again");
    require(std::filesystem::is_regular_file(run), "the run " + run + " is not a file");
    const h5::File f = h5::File::open_read(run);
    require(h5::exists(f.id(), "/rho_xt/rho"), run + " holds no rho(x, t) (/rho_xt): the run sampled none");
    require(h5::exists(f.id(), "/parameters"), run + " holds no /parameters: it is not a run's file");
    const h5::Handle parameters = h5::open_group(f.id(), "/parameters");
    const double lx = h5::read_double_attribute(parameters.get(), "lx");
    require(std::isfinite(lx) && lx > 0 && lx < 1e15,
            run + ": its /parameters lx " + format_number(lx) + " is not a box's length: the file is damaged");
    const h5::Handle root = h5::open_group(f.id(), "/");
    const std::map<std::string, std::string> recorded =
        h5::has_attribute(root.get(), "config") ? config_values(h5::read_string_attribute(root.get(), "config"))
                                               : std::map<std::string, std::string>{};
    for (const PhaseFlag& flag : phase_flags)
      if (app.count(std::string("--") + flag.key) == 0 && recorded.count(flag.key))
        phases.*flag.setting = recorded_number(run, flag.key, recorded.at(flag.key));
    if (app.count(std::string("--") + phase_threshold_key) == 0 && recorded.count(phase_threshold_key))
      phases.threshold = recorded_number(run, phase_threshold_key, recorded.at(phase_threshold_key));
    check_phase_flags(phases, lx);

    const h5::Rows rho = h5::read_double_rows(f.id(), "/rho_xt/rho");
    const std::vector<double> times = h5::read_doubles(f.id(), "/rho_xt/time", rho.rows);
    require_increasing(times, "/rho_xt/time");
    for (std::size_t k = 0; k < rho.values.size(); ++k)
      require(std::isfinite(rho.values[k]) && rho.values[k] >= 0,
              "/rho_xt/rho holds " + format_number(rho.values[k]) + " at row " + std::to_string(k / rho.width) +
                  ", bin " + std::to_string(k % rho.width) + ", not a density: the file is damaged");
    const MeanFlow flow(f.id(), h5::has_attribute(parameters.get(), "n")
                                    ? double(h5::read_int_attribute(parameters.get(), "n"))
                                    : 0.0);
    PhaseObserver observer(phases);
    const std::size_t bins = observer.bins_for(lx);
    require(rho.width > 0 && rho.width % bins == 0,
            "--phase-bin " + format_number(phases.bin_width) + ": the run's rho(x) has " + std::to_string(rho.width) +
                " bins of " + format_number(lx / double(std::max<std::size_t>(rho.width, 1))) +
                ", which do not sum into " + std::to_string(bins) + " bins of " +
                format_number(lx / double(bins)));
    const std::size_t group = rho.width / bins;
    // The analysis must never replace the run it reads, by whatever name (./run.h5, a link).
    std::error_code same_error;
    require(!std::filesystem::equivalent(run, RunFiles::resolve(out), same_error),
            "--out " + out + " is the run " + run + " being read: choose another --out");
    if (check) {
      print_checked(program, std::to_string(rho.rows) + " rows of " + std::to_string(rho.width) + " bins");
      return 0;
    }
    RunFiles files = RunFiles::claim(out, false, overwrite);
    if (!quiet)
      std::fprintf(stderr, "%s: %s: %zu rows of %zu bins, t = %g to %g, phases in %zu bins of %g\n", program,
                   run.c_str(), rho.rows, rho.width, times.empty() ? 0.0 : times.front(),
                   times.empty() ? 0.0 : times.back(), bins, lx / double(bins));

    RunOutput output(files.out(), RunFiles::new_run_id());
    std::vector<double> row(bins);
    for (std::size_t r = 0; r < rho.rows; ++r) {
      const double carried = observer.follow_flow(times[r], flow.at(times[r]));
      const std::vector<double> moved =
          in_frame(std::span(rho.values).subspan(r * rho.width, rho.width), carried / (lx / double(rho.width)));
      for (std::size_t b = 0; b < bins; ++b) {
        double sum = 0;
        for (std::size_t k = 0; k < group; ++k) sum += moved[b * group + k];
        row[b] = sum / double(group);
      }
      observer.sample_row(times[r], lx, row, output);
    }
    observer.write(output);
    Summary summary;
    summary.add("rows", double(rho.rows));
    observer.summarize(summary);
    {
      h5::Handle g = output.group("/");
      h5::set_attribute(g.get(), "program", std::string(program));
      h5::set_attribute(g.get(), "source", run);
      std::string settings;
      for (const PhaseFlag& flag : phase_flags) settings += std::string(flag.key) + "=" + format_number(phases.*flag.setting) + "\n";
      if (phases.threshold) settings += std::string(phase_threshold_key) + "=" + format_number(*phases.threshold) + "\n";
      h5::set_attribute(g.get(), "config", settings);
      for (const char* copied : {"engine", "run_id"})
        if (h5::has_attribute(root.get(), copied))
          h5::set_attribute(g.get(), std::string("source_") + copied, h5::read_string_attribute(root.get(), copied));
      h5::Handle s = output.group("/summary");
      summary.write(s.get());
    }
    summary.print(stdout);
    output.finish();
    std::printf("output: %s\n", files.out().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}
