#pragma once
// The benchmarks' scene: the paper's vibrated box (docs/physics.md) at a chosen density, and
// its steady state as the starting point of every measurement.
//
// The steady state takes ~500 time units to form (the profiles relax across Ly, whatever
// Lx), so a narrow tile of 1536 disks is relaxed once per density and copies of it are laid
// side by side along x to make wide boxes. Relaxing costs seconds to a minute; with a cache
// directory the tile is stored there and later benchmarks of the same scene load it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/scene_options.hpp"
#include "shaker/contact/restitution_calibration.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/state/box.hpp"
#include "shaker/state/particles.hpp"
#include "shaker/walls/wall_rules.hpp"

namespace shaker::bench {

inline constexpr std::size_t tile_n = 1536;  // disks in the relaxed tile

// shaker-box's defaults, so that the figures are those of the scene users run.
struct PaperScene {
  double n0 = SceneOptions::default_density;  // global number density N / (Lx Ly)
  double ly = SceneOptions{}.ly;
  double q = SceneOptions{}.q;  // restitution 1 - 2q
  double tc = SceneOptions{}.tc;
  double steps_per_contact = SceneOptions{}.steps_per_contact;
  double skin = SceneOptions{}.skin;
  bool adapt_skin = false;  // shaker-box's --adapt-skin
  double prune_shell = -1;  // DemSettings::prune_shell (the benchmarks' --prune-shell)
  NeighborMethod neighbor_method = NeighborMethod::cell_list;
  std::uint64_t seed = SceneOptions{}.seed;

  double lx(std::size_t n) const { return n / (n0 * ly); }
  Box box(std::size_t n) const { return {lx(n), ly, false}; }
  std::string contact_law = std::string(LinearSpringDashpot::name);  // shaker-box's --contact-law
  // As shaker-box sets it for a thermal wall at T = 1 from a start no hotter.
  ContactSpec contact() const {
    return {.restitution = 1 - 2 * q,
            .contact_time = tc,
            .steps_per_contact = steps_per_contact,
            .matched_up_to_speed = fastest_impact_speed,
            .speed_scale = 1};
  }
  double dt() const { return contact().time_step(); }
  DemSettings settings(std::size_t n) const {
    return {.box = box(n),
            .dt = dt(),
            .skin = skin,
            .adapt_skin = adapt_skin,
            .contact_reach = largest_reach(),
            .neighbor_method = neighbor_method,
            .reorder_every = 10,
            .prune_shell = prune_shell};
  }
  // The scene's law, which must be Law (with_law picks it from contact_law).
  template <class Law = LinearSpringDashpot>
  Law law() const {
    if (contact_law != Law::name)
      throw std::invalid_argument("the scene's contact law is " + contact_law + ", not " + std::string(Law::name));
    return Law::calibrate(contact()).law;
  }
  double largest_reach() const {
    return with_contact_law(contact_law, [&](auto law) { return decltype(law)::type::calibrate(contact()).law.largest_reach(); });
  }
  // f(std::type_identity<Law>{}) for the scene's contact law.
  template <class F>
  decltype(auto) with_law(F&& f) const {
    return with_contact_law(contact_law, std::forward<F>(f));
  }
  Wall<ThermalRule> thermal_bottom() const {
    return {.plane = WallPlane::bottom_of(box(0)), .rule = {.temperature = 1, .rng = {.seed = seed}}};
  }
  Wall<SpecularRule> elastic_top() const { return {.plane = {.position = ly, .normal = -1}, .rule = {}}; }
};

// The engine shaker-box runs for this scene: thermal bottom wall, elastic top wall, no
// body force, every pair tally its observers need (collisions, dissipation, virial).
inline constexpr PairNeeds box_tallies{true, true, true};
template <class Law = LinearSpringDashpot>
using BoxEngine = DemEngine<Law, Wall<ThermalRule>, Wall<SpecularRule>, NoBodyForce, box_tallies>;

// The steady state of `scene` with n disks: the relaxed tile repeated along x when n is a
// multiple of tile_n, otherwise n disks relaxed on their own. The relaxation always uses
// the cell-list builder and the default skin (they change the state only by round-off),
// so every neighbor setting starts from the same state. `cache_dir` empty: no cache.
Particles steady_state(const PaperScene& scene, std::size_t n, double t_relax, const std::string& cache_dir);

// `copies` copies of `tile` (a box of width tile_lx) side by side, forces zero.
Particles tiled(const Particles& tile, double tile_lx, std::size_t copies);

}  // namespace shaker::bench
