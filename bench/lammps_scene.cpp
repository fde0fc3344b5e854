#include "lammps_scene.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace shaker::bench {

namespace {

// bench/lammps/, found from this file's path (CMake compiles it by absolute path).
const std::filesystem::path inputs_dir = std::filesystem::path(__FILE__).parent_path() / "lammps";

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The last field of a breakdown line "Pair    | min | avg | max | %varavg | %total".
double total_share(const std::string& line) { return std::stod(line.substr(line.rfind('|') + 1)); }

// The timing of the run in the log at `path`, and LAMMPS's error line if it stopped on one.
LammpsTiming parse_log(const std::string& path, std::string& error) {
  std::ifstream in(path);
  LammpsTiming t;
  bool breakdown = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("LAMMPS (", 0) == 0) t.version = line.substr(8, line.find(')') - 8);
    if (line.rfind("ERROR", 0) == 0) error = line;
    unsigned long long steps = 0, atoms = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %llu steps with %llu atoms", &t.loop_seconds,
                    &t.procs, &steps, &atoms) == 4) {
      t.steps = steps;
      t.atoms = atoms;
    }
    if (line.rfind("MPI task timing breakdown", 0) == 0) breakdown = true;
    if (breakdown && line.empty() && !t.share.empty()) breakdown = false;
    if (breakdown)
      for (const char* name : {"Pair", "Neigh", "Comm", "Output", "Modify", "Other"})
        if (line.rfind(name, 0) == 0) t.share[name] = total_share(line);
  }
  return t;
}

}  // namespace

bool lammps_available() {
  return std::system("command -v lmp >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1") == 0;
}

GranHooke gran_hooke(const LinearSpringDashpot& law) {
  constexpr double m_eff = 0.5;  // two unit masses
  return {law.stiffness, law.damping / m_eff};
}

void write_lammps_data(const std::string& path, const Particles& p, const Box& box) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "shaker relaxed state, %zu disks\n\n%zu atoms\n1 atom types\n\n", p.size(), p.size());
  std::fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n", box.lx, box.ly);
  // id type diameter density x y z; x wrapped into the box (the state lags its last wrap).
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(f, "%zu 1 1 1 %.17g %.17g 0\n", i + 1, Box::wrap(p.x[i], box.lx), p.y[i]);
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i) std::fprintf(f, "%zu %.17g %.17g 0 0 0 0\n", i + 1, p.vx[i], p.vy[i]);
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

LammpsTiming run_lammps(const LammpsJob& job) {
  // Open MPI refuses root without these; no binding, as shaker's threads are not pinned;
  // one thread per rank (numpy's BLAS pool otherwise competes with the ranks). setenv(..., 0)
  // leaves a caller's own choice in place.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  setenv("OMPI_MCA_hwloc_base_binding_policy", "none", 0);
  setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 0);
  setenv("OMP_NUM_THREADS", "1", 0);
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  const std::string log = (std::filesystem::path(job.work_dir) / ("log." + job.tag)).string();
  std::ostringstream cmd;
  cmd.precision(17);
  cmd << "cd " << quoted(job.work_dir) << " && mpirun -np " << job.ranks << " lmp -nocite -screen none -log "
      << quoted(log) << " -in " << quoted((inputs_dir / "in.peer").string()) << " -var data "
      << quoted(job.data_file) << " -var kn " << job.law.kn << " -var gn " << job.law.gamma_n << " -var dt "
      << job.dt << " -var skin " << job.skin << " -var steps " << job.steps << " -var wall_lo 0.5 -var wall_hi "
      << job.ly - 0.5 << " -var thermal " << job.thermal_every << " -var wall_py "
      << quoted((inputs_dir / "thermal_wall.py").string()) << " -var seed " << job.seed << " >/dev/null 2>&1";
  std::filesystem::remove(log);
  const int rc = std::system(cmd.str().c_str());
  std::string error;
  const LammpsTiming t = parse_log(log, error);
  if (!error.empty())
    throw std::runtime_error("LAMMPS: " + error + " (log " + log + ")" +
                             (job.thermal_every > 0 ? "; the thermal wall needs Debian's python3-lammps" : ""));
  if (rc != 0 || t.steps == 0) throw std::runtime_error("LAMMPS run failed: " + cmd.str());
  return t;
}

}  // namespace shaker::bench
