#pragma once
// The LAMMPS side of shaker-bench-peer: a starting state written as a LAMMPS data file,
// LAMMPS run on it (mpirun -np k lmp, input bench/lammps/in.peer), and its own account of
// the run read back from its log.
#include <cstdint>
#include <map>
#include <string>

#include "shaker/contact/linear_spring_dashpot.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"

namespace shaker::bench {

// Whether `lmp` and `mpirun` are on PATH.
bool lammps_available();

// pair_style gran/hooke's normal coefficients for shaker's law. gran/hooke's normal force
// is kn delta + m_eff gamma_n (approach speed), m_eff = m_i m_j / (m_i + m_j) = 1/2.
struct GranHooke {
  double kn = 0;       // = k
  double gamma_n = 0;  // = gamma / m_eff
};
GranHooke gran_hooke(const LinearSpringDashpot& law);

// Disks of diameter 1 with their positions and velocities, as a data file for atom_style
// sphere (the mass is set by the input).
void write_lammps_data(const std::string& path, const Particles& p, const Box& box);

struct LammpsJob {
  std::string data_file;
  std::string work_dir;  // where the log goes
  std::string tag;       // names the log
  GranHooke law;
  double dt = 0;
  double skin = 0;  // neighbor skin
  double ly = 0;
  std::uint64_t steps = 0;
  int ranks = 1;
  int thermal_every = 0;  // steps between thermal-wall callbacks; 0: elastic bottom wall
  std::uint64_t seed = 1;
};

// LAMMPS's "Loop time of X on P procs for S steps with N atoms" (setup excluded) and its
// timing breakdown.
struct LammpsTiming {
  std::string version;
  double loop_seconds = 0;
  int procs = 0;
  std::uint64_t steps = 0;
  std::uint64_t atoms = 0;
  std::map<std::string, double> share;  // Pair, Neigh, Comm, Output, Modify, Other: % of the loop
  double particle_steps_per_s() const { return double(steps) * atoms / loop_seconds; }
};

// Runs the job and parses its log; throws std::runtime_error with LAMMPS's error line.
LammpsTiming run_lammps(const LammpsJob& job);

}  // namespace shaker::bench
