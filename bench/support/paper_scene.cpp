#include "paper_scene.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "shaker/init/initial_state.hpp"
#include "state_file.hpp"

namespace shaker::bench {

namespace {

template <class Law>
using RelaxEngine = DemEngine<Law, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, PairNeeds{}>;

Particles relax(PaperScene scene, std::size_t n, double t_relax) {
  scene.skin = PaperScene{}.skin;
  scene.neighbor_method = NeighborMethod::cell_list;
  return scene.with_law([&](auto type) {
    using Law = typename decltype(type)::type;
    RelaxEngine<Law> e(scene.settings(n), scene.law<Law>(), initial_state({n, 1.0, scene.seed}, scene.box(n)),
                       scene.thermal_bottom(), scene.elastic_top());
    e.run(static_cast<std::uint64_t>(t_relax / scene.dt()));
    return e.particles();
  });
}

// Everything the relaxed state depends on, as a file name.
std::string cache_name(const PaperScene& s, std::size_t n, double t_relax) {
  std::ostringstream name;
  name << "steady-n" << n << "-n0_" << s.n0 << "-ly_" << s.ly << "-q_" << s.q << "-tc_" << s.tc << "-spc_"
       << s.steps_per_contact << (s.contact_law == LinearSpringDashpot::name ? "" : "-" + s.contact_law) << "-t_" << t_relax << "-seed_" << s.seed << ".h5";
  return name.str();
}

Particles relaxed_cached(const PaperScene& scene, std::size_t n, double t_relax, const std::string& cache_dir) {
  if (cache_dir.empty()) return relax(scene, n, t_relax);
  const std::filesystem::path path = std::filesystem::path(cache_dir) / cache_name(scene, n, t_relax);
  if (std::filesystem::exists(path)) return load_state(path);
  std::fprintf(stderr, "# relaxing %zu disks at n0 = %g for %g time units (cached in %s)\n", n, scene.n0, t_relax,
               path.c_str());
  std::filesystem::create_directories(cache_dir);
  Particles p = relax(scene, n, t_relax);
  save_state(p, path);
  return p;
}

}  // namespace

Particles tiled(const Particles& tile, double tile_lx, std::size_t copies) {
  Particles p;
  p.resize(tile.size() * copies);
  for (std::size_t c = 0; c < copies; ++c)
    for (std::size_t i = 0; i < tile.size(); ++i) {
      const std::size_t k = c * tile.size() + i;
      p.x[k] = Box::wrap(tile.x[i], tile_lx) + c * tile_lx;
      p.y[k] = tile.y[i];
      p.vx[k] = tile.vx[i];
      p.vy[k] = tile.vy[i];
    }
  return p;
}

Particles steady_state(const PaperScene& scene, std::size_t n, double t_relax, const std::string& cache_dir) {
  if (n % tile_n != 0) return relaxed_cached(scene, n, t_relax, cache_dir);
  return tiled(relaxed_cached(scene, tile_n, t_relax, cache_dir), scene.lx(tile_n), n / tile_n);
}

}  // namespace shaker::bench
