// One soft-disk system over MPI ranks (dem/tile_ranks.hpp), run to a number of steps and
// described by rank 0 on one line: the state digest and the ledger, every double in hex,
// so that runs under different rank and thread counts compare as strings
// (dem_ranks_test.sh). Alone (one rank) the engine steps every disk itself: the reference.
//
//   dem_ranks_check LAW N LX LY STEPS THREADS [save AT FILE | resume FILE | traffic]
//     LAW: plain (the linear spring-dashpot, fixed skin) or matched (hard-disk matching,
//     whose contacts keep a history across list builds and reorders, and the adapted skin)
//     save AT FILE: the state at step AT saved to FILE (gathered by rank 0), then on
//     resume FILE: continued from FILE, saved under any number of ranks
//     traffic: also, on stderr, what each rank exchanged at the last step
#include <mpi.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaker/dem/mpi_transport.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

template <class Engine>
std::string describe(Engine& e) {
  e.gather_particles();
  const Ledger& l = e.ledger();
  char line[1024];
  std::snprintf(line, sizeof line,
                "digest %s steps %llu builds %llu skin %a contacts %llu dissipated %a virial %a %a bottom %llu %a %a "
                "top %llu %a %a",
                hex_digest(state_digest(e.particles(), e.settings().box, l.steps)).c_str(),
                static_cast<unsigned long long>(l.steps), static_cast<unsigned long long>(l.neighbor_builds),
                e.settings().skin, static_cast<unsigned long long>(l.pairs.contacts_begun), l.pairs.dissipated_energy,
                l.pairs.virial_xx_time_integral, l.pairs.virial_yy_time_integral,
                static_cast<unsigned long long>(l.bottom_wall_hits), l.bottom_wall_injected, l.bottom_wall_impulse,
                static_cast<unsigned long long>(l.top_wall_hits), l.top_wall_injected, l.top_wall_impulse);
  return line;
}

int run(int argc, char** argv, RankTransport& ranks) {
  const std::string usage =
      "usage: dem_ranks_check plain|matched N LX LY STEPS THREADS [save AT FILE | resume FILE | traffic]";
  if (argc < 7 || argc > 10) throw std::invalid_argument(usage);
  const std::string mode = argc > 7 ? argv[7] : "";
  if (!((argc == 10 && mode == "save") || (argc == 9 && mode == "resume") || (argc == 8 && mode == "traffic") ||
        argc == 7))
    throw std::invalid_argument(usage);
  const std::string law = argv[1];
  if (law != "plain" && law != "matched") throw std::invalid_argument("LAW " + law + ": plain or matched");
  SmallScene s{.n = std::stoul(argv[2]), .lx = std::stod(argv[3]), .ly = std::stod(argv[4]), .restitution = 0.9};
  s.adapt_skin = law == "matched";
  if (law == "matched") s.matched_up_to_speed = 4;
  const auto steps = std::stoull(argv[5]);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::stoi(argv[6]));
  std::string line;
  s.with_law([&](const auto& contact_law) {
    DemSettings settings = s.settings();
    settings.ranks = &ranks;
    using Engine = ThermalBoxOf<std::decay_t<decltype(contact_law)>>;
    const auto bottom = thermal_bottom(s.wall_temperature, s.seed);
    if (mode == "resume") {
      h5::File file = h5::File::open_read(argv[8]);
      Engine e(settings, contact_law, read_dem_state(file.id(), settings), bottom, elastic_top(s.ly));
      e.run(steps - e.steps());
      line = describe(e);
      return;
    }
    Engine e(settings, contact_law, s.initial(), bottom, elastic_top(s.ly));
    if (mode == "save") {
      e.run(std::stoull(argv[8]));
      const DemState state = e.gathered_state();
      if (ranks.rank() == 0) {
        h5::File file = h5::File::create(argv[9]);
        write_engine_state(file.id(), state);
      }
    }
    e.run(steps - e.steps());
    line = describe(e);
    if (mode == "traffic") {
      const auto t = e.ghost_traffic();
      const unsigned long long mine[] = {t.peers, t.tiles_received, t.bytes_sent};
      std::vector<unsigned long long> all(3 * ranks.size());
      MPI_Gather(mine, 3, MPI_UNSIGNED_LONG_LONG, all.data(), 3, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
      for (int r = 0; ranks.rank() == 0 && r < ranks.size(); ++r)
        std::fprintf(stderr, "rank %d: %llu peers, %llu ghost tiles, %llu bytes sent a step\n", r, all[3 * r],
                     all[3 * r + 1], all[3 * r + 2]);
    }
  });
  if (ranks.rank() == 0) std::printf("%s\n", line.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int code = 0;
  try {
    MpiTransport ranks(MPI_COMM_WORLD);
    code = run(argc, argv, ranks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_ranks_check: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
