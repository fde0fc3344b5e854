// Neighbor lists (neighbor/neighbor_list.hpp) against an O(N^2) oracle: the binning by
// cell against a plain stable sort, both builders on static configurations, the engine's list through many rebuilds, the builders'
// interchangeability, and identities kept through reordering.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <tbb/global_control.h>

#include "shaker/neighbor/adaptive_skin.hpp"
#include "shaker/neighbor/cell_binning.hpp"
#include "shaker/neighbor/once_within_tiles.hpp"
#include "shaker/neighbor/pair_density.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;

namespace {

using PairSet = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Every ordered pair (i, j), i != j, closer than the cutoff (minimum image), sorted.
PairSet brute_force_pairs(const Particles& p, const Box& box, double cutoff) {
  PairSet out;
  const double rc2 = cutoff * cutoff;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if (i != j && squared_distance(p, box, i, j) < rc2) out.emplace_back(i, j);
  return out;
}

// Every ordered pair the list pairs, whether it holds the pair in both rows or once.
PairSet list_pairs(const NeighborList& list) {
  PairSet out;
  for (std::uint32_t i = 0; i < list.rows(); ++i) list.for_each_partner(i, [&](std::uint32_t j) { out.emplace_back(i, j); });
  std::sort(out.begin(), out.end());
  return out;
}

bool in_row(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  const auto b = list.neighbors.begin() + list.offsets[i], e = list.neighbors.begin() + list.offsets[i + 1];
  return std::binary_search(b, e, j);
}

// Whether the list pairs i < j as it should: in i's row alone where it lists pairs of one
// block once, in both rows otherwise.
bool paired(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  if (list.once_within > 0 && in_one_tile(i, j, list.once_within)) return in_row(list, i, j) && !in_row(list, j, i);
  return in_row(list, i, j) && in_row(list, j, i);
}

// Shape of a compressed-row list: N rows, consistent offsets, rows strictly ascending and
// free of self pairs, and j in row i iff i in row j.
void check_structure(const NeighborList& list, std::size_t n) {
  REQUIRE(list.offsets.size() == n + 1);
  CHECK(list.offsets[0] == 0);
  CHECK(list.offsets[n] == list.neighbors.size());
  std::size_t unsorted = 0, self = 0, asymmetric = 0, out_of_range = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    REQUIRE(list.offsets[i] <= list.offsets[i + 1]);
    for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m) {
      const std::uint32_t j = list.neighbors[m];
      if (j >= n) {
        ++out_of_range;
        continue;
      }
      if (m > list.offsets[i] && !(list.neighbors[m - 1] < j)) ++unsorted;
      if (j == i) ++self;
      if (!in_row(list, j, i)) ++asymmetric;
    }
  }
  CHECK(out_of_range == 0);
  CHECK(unsorted == 0);
  CHECK(self == 0);
  CHECK(asymmetric == 0);
  CHECK(list.neighbors.size() % 2 == 0);
}

// Number of pairs the list and the oracle disagree on (both directions).
std::size_t mismatches(const PairSet& a, const PairSet& b) {
  PairSet diff;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
  return diff.size();
}

const char* method_name(NeighborMethod m) { return m == NeighborMethod::cell_list ? "cell_list" : "kd_tree"; }

constexpr NeighborMethod methods[] = {NeighborMethod::cell_list, NeighborMethod::kd_tree};

// Disks on and just inside the periodic edges, next to each other across them, so that a
// pair is found only through the minimum image.
void put_disks_on_edges(Particles& p, const Box& box) {
  REQUIRE(p.size() >= 8);
  const double lx = box.lx, ly = box.ly;
  const double near_top = box.periodic_y ? ly - 1e-12 : ly - 0.5;
  const double near_bottom = box.periodic_y ? 0.0 : 0.5;
  const double xs[8] = {0.0, std::nextafter(lx, 0.0), 0.3, lx - 0.4, 0.0, lx - 0.2, 0.6, lx - 0.6};
  const double ys[8] = {5.0, 5.0, 5.5, 5.2, near_bottom, near_top, near_top, near_bottom};
  for (int k = 0; k < 8; ++k) {
    p.x[k] = xs[k];
    p.y[k] = ys[k];
  }
}

void check_builders_against_oracle(const Particles& p, const Box& box, double cutoff, const std::string& what) {
  const PairSet oracle = brute_force_pairs(p, box, cutoff);
  for (const NeighborMethod method : methods) {
    INFO(what << ", " << method_name(method) << ", cutoff " << cutoff);
    NeighborList list;
    build_neighbor_list(method, p, box, cutoff, list);
    check_structure(list, p.size());
    CHECK(list.cutoff == cutoff);
    const PairSet found = list_pairs(list);
    INFO("pairs found " << found.size() / 2 << ", oracle " << oracle.size() / 2);
    CHECK(mismatches(found, oracle) == 0);
    // The entries within two radii, as the adapted skin has the builder count them: the
    // oracle's pairs (each in both rows) closer than each; the list itself unchanged.
    EntryCounts counts{.inner = std::min(1.0, 0.8 * cutoff), .middle = 0.5 * (1 + cutoff)};
    NeighborList counted;
    build_neighbor_list(method, p, box, cutoff, counted, &counts);
    CHECK(counted.neighbors == list.neighbors);
    std::uint64_t within_inner = 0, within_middle = 0;
    for (const auto& [i, j] : oracle) {
      const double d2 = squared_distance(p, box, i, j);
      within_inner += d2 < counts.inner * counts.inner;
      within_middle += d2 < counts.middle * counts.middle;
    }
    CHECK(counts.within_inner == within_inner);
    CHECK(counts.within_middle == within_middle);
    // The cell list sums the density from its own cells: the bits of binning the
    // positions afresh, which is how a state read back recounts it.
    CHECK(counts.pair_density == pair_density(p.x, p.y, box, cutoff));
    // Pairs listed once within blocks of consecutive disks, as the engine has them built:
    // the full rows less the disks of each row's block below its own, the same counts of
    // the full list, the pairs of one block counted; and the same list as the full one
    // halved afterwards, each kept entry traced to its entry in the full list.
    for (const std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{32}, p.size()}) {
      INFO("pairs listed once within blocks of " << block);
      EntryCounts once_counts = counts;
      NeighborList once;
      build_neighbor_list(method, p, box, cutoff, once, &once_counts, block);
      CHECK(once.once_within == block);
      CHECK(list_pairs(once) == oracle);
      std::size_t wrong_rows = 0;
      for (std::uint32_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint32_t> expected;
        for (std::uint32_t m = list.offsets[i]; m < list.offsets[i + 1]; ++m)
          if (const std::uint32_t j = list.neighbors[m]; !(j < i && in_one_tile(i, j, block))) expected.push_back(j);
        wrong_rows += !std::equal(expected.begin(), expected.end(), once.neighbors.begin() + once.offsets[i],
                                  once.neighbors.begin() + once.offsets[i + 1]) ||
                      expected.size() != once.offsets[i + 1] - once.offsets[i];
      }
      CHECK(wrong_rows == 0);
      std::uint64_t in_one_block = 0;
      for (const auto& [i, j] : oracle) in_one_block += i < j && in_one_tile(i, j, block);
      CHECK(once_counts.listed_once == in_one_block);
      CHECK(once.pairs() == oracle.size() / 2);
      CHECK(once_counts.within_inner == within_inner);
      CHECK(once_counts.within_middle == within_middle);
      NeighborList halved = list;
      std::vector<std::uint32_t> kept_from;
      CHECK(list_once_within_tiles(halved, block, &kept_from) == in_one_block);
      CHECK(halved.offsets == once.offsets);
      CHECK(halved.neighbors == once.neighbors);
      REQUIRE(kept_from.size() == halved.neighbors.size());
      std::size_t traced_wrong = 0;
      for (std::size_t m = 0; m < kept_from.size(); ++m) traced_wrong += list.neighbors[kept_from[m]] != halved.neighbors[m];
      CHECK(traced_wrong == 0);
      // Halving again changes nothing.
      NeighborList again = halved;
      CHECK(list_once_within_tiles(again, block) == in_one_block);
      CHECK(again.neighbors == halved.neighbors);
    }
  }
}

}  // namespace

TEST_CASE("binning by cell is the stable sort by cell at any thread count") {
  // Large enough for the parallel passes (from 8192 disks) and for many blocks and groups
  // of cells, with grids of more cells than disks (the paper's gas), of fewer cells than
  // the 64 groups, and of a single column; and one size below the parallel threshold.
  struct Case {
    Box box;
    double cell_size;
    std::size_t n;
    bool clustered;  // half the disks in one corner cell, the rest spread
  };
  const Case cases[] = {{{400, 100, false}, 1.3, 20000, false},
                        {{400, 100, false}, 1.3, 20000, true},
                        {{12, 9, true}, 2.5, 17000, false},
                        {{3.9, 300, true}, 1.3, 9000, true},
                        {{60, 40, false}, 1.3, 5000, false}};
  for (const Case& c : cases) {
    const CellGrid grid(c.box, c.cell_size);
    std::mt19937_64 gen(2024 + c.n + grid.cells());
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Particles p;
    p.resize(c.n);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool corner = c.clustered && i % 2 == 0;
      p.x[i] = (corner ? 0.5 * c.cell_size : c.box.lx) * u01(gen);
      p.y[i] = (corner ? 0.5 * c.cell_size : c.box.ly) * u01(gen);
    }
    std::vector<std::uint32_t> expected(c.n);
    std::iota(expected.begin(), expected.end(), 0u);
    std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) {
      return grid.cell(p.x[a], p.y[a]) < grid.cell(p.x[b], p.y[b]);
    });
    scratch_vector<std::uint32_t> expected_start(grid.cells() + 1, 0);
    for (std::size_t i = 0; i < c.n; ++i) ++expected_start[grid.cell(p.x[i], p.y[i]) + 1];
    std::partial_sum(expected_start.begin(), expected_start.end(), expected_start.begin());
    for (const int threads : {1, 2, 3, 8}) {
      INFO(c.n << " disks on " << grid.nx << " x " << grid.ny << " cells, " << threads << " threads"
               << (c.clustered ? ", clustered" : ""));
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const CellBinning binning = bin_by_cell(p, grid);
      CHECK(binning.sorted == expected);
      CHECK(binning.start == expected_start);
    }
  }
}

TEST_CASE("both builders find exactly the oracle's pairs in initial states") {
  const double cutoff = 1.3;
  for (const bool periodic_y : {false, true})
    for (const double phi : {0.05, 0.3, 0.7})
      for (const std::uint64_t seed : {3ull, 11ull}) {
        const Box box{20, 30, periodic_y};
        const auto n = static_cast<std::size_t>(phi * box.area() / (M_PI / 4));
        Particles p = initial_state({n, 1.0, seed}, box);
        put_disks_on_edges(p, box);
        check_builders_against_oracle(p, box, cutoff,
                                      "initial state phi " + std::to_string(phi) + " n " + std::to_string(n) +
                                          " seed " + std::to_string(seed) + (periodic_y ? " periodic y" : " walls"));
      }
}

TEST_CASE("both builders find exactly the oracle's pairs among overlapping random points") {
  // Uniform points overlap freely: many more neighbors per disk than a gas, several per
  // cell, and disks pushed slightly past a wall as a drift leaves them.
  for (const bool periodic_y : {false, true})
    for (const double cutoff : {1.3, 1.05, 2.0}) {
      const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(100 * cutoff) + periodic_y;
      std::mt19937_64 gen(seed);
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      const Box box{17.3, 12.1, periodic_y};
      Particles p;
      p.resize(900);
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[i] = box.lx * u01(gen);
        p.y[i] = periodic_y ? box.ly * u01(gen) : 0.45 + (box.ly - 0.9) * u01(gen);
      }
      put_disks_on_edges(p, box);
      check_builders_against_oracle(p, box, cutoff,
                                    "uniform points seed " + std::to_string(seed) + (periodic_y ? " periodic y" : " walls"));
    }
}

TEST_CASE("both builders are exact in the narrowest box the engine accepts") {
  // The engine refuses sides below 3 (1 + skin): this is three cells across, the fewest
  // for which the cell stencil visits no cell twice.
  const double cutoff = 1.3;
  const Box box{3 * cutoff, 3 * cutoff, true};
  const std::uint64_t seed = 5;
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Particles p;
  p.resize(40);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = box.lx * u01(gen);
    p.y[i] = box.ly * u01(gen);
  }
  check_builders_against_oracle(p, box, cutoff, "narrow box seed " + std::to_string(seed));
}

TEST_CASE("both builders are exact where the narrowest box rounds down to two cells") {
  // 3 (1 + skin) / (1 + skin) rounds below 3 at these skins, so the grid has
  // two cells across: the stencil must still visit both columns, each once (0.3 is the
  // ordinary case, three cells).
  for (const double skin : {0.39, 0.4, 0.48, 0.3}) {
    const double cutoff = 1 + skin;
    const Box box{3 * cutoff, 4 * 3 * cutoff, false};
    INFO("skin " << skin << ": lx / cutoff = " << box.lx / cutoff);
    std::mt19937_64 gen(77);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    Particles p;
    p.resize(120);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] = box.lx * u01(gen);
      p.y[i] = 0.5 + (box.ly - 1) * u01(gen);
    }
    check_builders_against_oracle(p, box, cutoff, "box of 3 cutoffs, skin " + std::to_string(skin));
  }
}

namespace {

struct RebuildStats {
  std::uint64_t rebuilds_checked = 0;
  std::size_t wrong_builds = 0, missing_contacts = 0;
  std::uint64_t first_bad_step = 0;
};

// After every step: each touching pair is in the list; after every rebuild: the list is
// the oracle's at 1 + skin (the skin of that build, which an adapted skin changes) for the
// positions it was built from (still the current ones: forces do not move disks).
template <class Engine>
RebuildStats follow_rebuilds(Engine& engine, std::uint64_t steps) {
  RebuildStats s;
  const Box box = engine.settings().box;
  std::uint64_t builds = engine.ledger().neighbor_builds;
  for (std::uint64_t k = 0; k < steps; ++k) {
    engine.step();
    const Particles& p = engine.particles();
    const NeighborList& list = engine.neighbor_list();
    if (engine.ledger().neighbor_builds != builds) {
      builds = engine.ledger().neighbor_builds;
      ++s.rebuilds_checked;
      const double cutoff = 1 + engine.settings().skin;
      if (list.cutoff != cutoff && s.wrong_builds++ == 0 && s.missing_contacts == 0) s.first_bad_step = engine.steps();
      const PairSet found = list_pairs(list);
      if (list.rows() != p.size() || mismatches(found, brute_force_pairs(p, box, cutoff)) != 0) {
        if (s.wrong_builds++ == 0 && s.missing_contacts == 0) s.first_bad_step = engine.steps();
      }
    }
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j)
        if (squared_distance(p, box, i, j) < 1 && !paired(list, i, j)) {
          if (s.missing_contacts++ == 0 && s.wrong_builds == 0) s.first_bad_step = engine.steps();
        }
  }
  return s;
}

SmallScene dense_scene(NeighborMethod method) {
  SmallScene scene;
  scene.n = 600;
  scene.lx = 20;
  scene.ly = 40;
  scene.steps_per_contact = 10;  // larger dt: more rebuilds per step
  scene.neighbor = method;
  scene.seed = 21;
  return scene;
}

}  // namespace

TEST_CASE("the engine's neighbor list is exact after every rebuild and valid after every step") {
  const std::uint64_t steps = 2500;
  for (const NeighborMethod method : methods)
    for (const bool periodic : {false, true})
      for (const bool adapt : {false, true}) {
        SmallScene scene = dense_scene(method);
        // Adapted from a skin far from the one it settles at, so that the builds' cutoffs change.
        scene.adapt_skin = adapt;
        if (adapt) scene.skin = 0.8;
        INFO(method_name(method) << (periodic ? " periodic box" : " thermal box") << (adapt ? ", skin adapted" : "")
                                 << " seed " << scene.seed << " n " << scene.n << " box " << scene.lx << " x "
                                 << scene.ly);
        RebuildStats s;
        std::uint64_t contacts = 0;
        double skin = 0;
        auto follow = [&](auto engine) {
          s = follow_rebuilds(engine, steps);
          contacts = engine.ledger().pairs.contacts_begun;
          skin = engine.settings().skin;
        };
        if (periodic)
          follow(scene.periodic_box());
        else
          follow(scene.thermal_box());
        std::printf("%s %s%s: %llu rebuilds checked, %llu contacts, %zu wrong builds, %zu missing contacts, "
                    "skin %.3f\n",
                    method_name(method), periodic ? "periodic" : "thermal", adapt ? " adapted" : "",
                    (unsigned long long)s.rebuilds_checked, (unsigned long long)contacts, s.wrong_builds,
                    s.missing_contacts, skin);
        INFO("first bad step " << s.first_bad_step);
        CHECK(s.rebuilds_checked >= 20);
        CHECK(contacts > 100);
        CHECK(s.wrong_builds == 0);
        CHECK(s.missing_contacts == 0);
        // The skin moved from where it started only where it adapts.
        CHECK((skin != scene.skin) == adapt);
      }
}

// A gas whose fastest disks move `rate` per step, with `inside` list entries per disk
// within the base and `shell` per unit of shell area beyond it: the builds it forces, each
// seeing the entries its skin gives. `prune_shell` as DemSettings'.
struct SkinGas {
  double rate, base, inside, shell, prune_shell = 0;
  AdaptiveSkin::Build build(double skin) const {
    return {.skin = skin,
            .steps = static_cast<std::uint64_t>(std::ceil(0.5 * skin / rate)),
            .base = base,
            .entries_inside = inside,
            .entries_inner_shell = shell * area(0.5 * skin),
            .entries_outer_shell = shell * (area(skin) - area(0.5 * skin)),
            .pair_density = shell / M_PI,
            .prune_shell = prune_shell};
  }
  double area(double x) const { return (base + x) * (base + x) - base * base; }
  // The skins of `builds` builds from `skin` on.
  std::vector<double> skins(double skin = 0.3, int builds = 40) const {
    std::vector<double> out;
    for (int k = 0; k < builds; ++k) out.push_back(skin = AdaptiveSkin::next(build(skin), 10));
    return out;
  }
  double settled(double from = 0.3) const { return skins(from).back(); }
  // The model at the true rate (every build's counts are the gas's whatever its skin).
  double cost(double s) const { return AdaptiveSkin::cost(build(0.3), rate, s); }
};

TEST_CASE("the adapted skin settles at the least of its cost model, within the box and two steps a build") {
  using Gas = SkinGas;
  double previous_rate_skin = 0;
  for (const double rate : {5e-4, 2.5e-3, 1e-2, 5e-2}) {
    double previous_shell_skin = 100;
    for (const double shell : {0.1, 0.6, 2.0}) {
      for (const double base : {1.0, 1.1}) {
        const Gas gas{rate, base, 0.5, shell};
        const double skin = gas.settled();
        INFO("rate " << rate << " per step, shell " << shell << ", base " << base << ": settled at skin " << skin);
        CHECK(skin >= AdaptiveSkin::narrowest);
        CHECK(0.5 * skin / rate >= AdaptiveSkin::min_steps_per_build - 1);
        // Least where it settles (the model at the true rate), to within the whole steps of
        // an interval, unless held at the narrowest.
        const auto cost = [&](double s) { return AdaptiveSkin::cost(gas.build(skin), rate, s); };
        if (skin > 1.01 * AdaptiveSkin::narrowest) CHECK(cost(skin) <= 1.02 * cost(0.8 * skin));
        CHECK(cost(skin) <= 1.02 * cost(1.25 * skin));
        if (base == 1.0) {
          CHECK(skin <= previous_shell_skin);  // more pairs in a wider shell, a skin no wider
          previous_shell_skin = skin;
          if (shell == 0.6) {
            CHECK(skin >= previous_rate_skin);  // faster disks, a skin no narrower
            previous_rate_skin = skin;
          }
        }
      }
    }
  }
  // Strictly, where neither is held at the narrowest.
  CHECK(Gas{1e-2, 1, 0.5, 0.1}.settled() > Gas{1e-2, 1, 0.5, 2.0}.settled());
  CHECK(Gas{5e-2, 1, 0.5, 0.6}.settled() > Gas{1e-2, 1, 0.5, 0.6}.settled());
  // Never wider than the box allows, never so narrow that the list is rebuilt at every step.
  const Gas fast{0.2, 1, 0.5, 0.6};
  CHECK(AdaptiveSkin::next(fast.build(1.0), 0.4) == 0.4);
  for (const double skin : {0.01, 0.05, 0.3}) {
    AdaptiveSkin::Build every_step = fast.build(skin);
    every_step.steps = 1;
    CHECK(AdaptiveSkin::next(every_step, 10) >= 2 * skin);
  }
}

TEST_CASE("the adapted skin weighing pruned entries settles in one valley of its model, and leaves it for a cheaper one") {
  // Pruning (pruned_entries.hpp) makes a wide skin's entries cheaper to carry, so the model
  // can have two valleys: the skin of a scan of every entry, and a wider one.
  for (const double rate : {5e-4, 2.5e-3, 1e-2}) {
    for (const double inside : {0.5, 2.0}) {
      for (const double shell : {0.1, 0.6, 2.0}) {
        const SkinGas pruned{rate, 1.0, inside, shell, -1}, every_entry{rate, 1.0, inside, shell, 0};
        const std::vector<double> skins = pruned.skins();
        const double skin = skins.back();
        INFO("rate " << rate << ", inside " << inside << ", shell " << shell << ": settled at " << skin);
        CHECK(skin >= AdaptiveSkin::narrowest);
        CHECK(0.5 * skin / rate >= AdaptiveSkin::min_steps_per_build - 1);
        // Settled: the last builds' skins within a few % (the whole steps of an interval).
        const auto [lo, hi] = std::minmax_element(skins.end() - 10, skins.end());
        CHECK(*hi <= 1.03 * *lo);
        // At a least of the model, and no costlier than the skin a scan of every entry takes
        // but by the gain it needs to change valleys.
        if (skin > 1.01 * AdaptiveSkin::narrowest) CHECK(pruned.cost(skin) <= 1.02 * pruned.cost(0.8 * skin));
        CHECK(pruned.cost(skin) <= 1.02 * pruned.cost(1.25 * skin));
        CHECK(pruned.cost(skin) <= (1.02 / (1 - AdaptiveSkin::switch_gain)) * pruned.cost(every_entry.settled()));
        // Pruning only lowers the model.
        for (const double s : {0.1, 0.3, 1.0}) CHECK(pruned.cost(s) <= every_entry.cost(s));
      }
    }
  }
  // Two valleys 2% apart in cost (at ~0.31 and ~0.67): the skin stays in the one it starts
  // in, so that the scatter of the fastest disk does not send it back and forth.
  const SkinGas close{2.5e-3, 1.0, 0.5, 0.6, -1};
  REQUIRE(close.cost(0.31) < close.cost(0.45));
  REQUIRE(close.cost(0.67) < close.cost(0.45));
  REQUIRE(std::abs(close.cost(0.31) / close.cost(0.67) - 1) < AdaptiveSkin::switch_gain);
  CHECK(close.settled(0.2) < 0.4);
  CHECK(close.settled(1.0) > 0.55);
  // Two valleys 13% and 9% apart in cost, a low hill between (where pruning starts to pay):
  // from the dearer it leaves for the cheaper, the narrower one in the first gas, the wider
  // in the second.
  const SkinGas narrow_cheaper{5e-4, 1.0, 0.3, 0.05, -1}, wide_cheaper{2e-4, 1.0, 0.1, 0.1, -1};
  REQUIRE(narrow_cheaper.cost(0.44) < (1 - AdaptiveSkin::switch_gain) * narrow_cheaper.cost(1.85));
  REQUIRE(narrow_cheaper.cost(1.09) > narrow_cheaper.cost(1.85));
  CHECK(narrow_cheaper.settled(2.0) < 0.7);
  CHECK(narrow_cheaper.settled(0.3) < 0.7);
  REQUIRE(wide_cheaper.cost(0.9) < (1 - AdaptiveSkin::switch_gain) * wide_cheaper.cost(0.216));
  REQUIRE(wide_cheaper.cost(0.252) > wide_cheaper.cost(0.216));
  CHECK(wide_cheaper.settled(0.2) > 0.5);
  CHECK(wide_cheaper.settled(1.0) > 0.5);
  // A fixed shell: the model weighs that shell's prunes, however costly.
  const SkinGas fixed{1e-2, 1.0, 0.5, 0.6, 0.05};
  CHECK(fixed.cost(0.5) > SkinGas{1e-2, 1.0, 0.5, 0.6, 0}.cost(0.5));
}

// What the engine feeds the adapted skin, against counts made here from the positions at
// each build: the entries of the full list (each pair in both rows) within the base, in
// each half of the shell, the share of them the engine's list holds, and the wall
// candidates within each half of the skin.
TEST_CASE("the adapted skin weighs the counts of the list's build") {
  for (const NeighborMethod method : methods)
    for (const bool periodic : {false, true}) {
      SmallScene scene = dense_scene(method);
      scene.adapt_skin = true;
      scene.skin = 0.8;
      INFO(method_name(method) << (periodic ? " periodic box" : " thermal box"));
      auto check_builds = [&](auto engine) {
        std::uint64_t builds = engine.ledger().neighbor_builds, checked = 0;
        double walls_seen = 0;
        for (std::uint64_t k = 0; k < 1500 && checked < 8; ++k) {
          engine.step();
          if (engine.ledger().neighbor_builds == builds) continue;
          builds = engine.ledger().neighbor_builds;
          ++checked;
          // Right after a build the positions are those it was made from.
          const Particles& p = engine.particles();
          const Box box = engine.settings().box;
          const AdaptiveSkin::Build b = engine.skin_build();
          const double skin = engine.settings().skin, base = b.base, mid = base + 0.5 * skin;
          INFO("build " << builds << ", skin " << skin);
          REQUIRE(b.skin == skin);
          CHECK(b.steps == 0);
          double inside = 0, inner = 0, outer = 0;
          for (const auto& [i, j] : brute_force_pairs(p, box, base + skin)) {
            const double r = std::sqrt(squared_distance(p, box, i, j));
            (r < base ? inside : r < mid ? inner : outer) += 1;  // ordered pairs: both rows of the full list
          }
          const double n = static_cast<double>(p.size());
          CHECK(b.entries_inside == doctest::Approx(inside / n).epsilon(1e-12));
          CHECK(b.entries_inner_shell == doctest::Approx(inner / n).epsilon(1e-12));
          CHECK(b.entries_outer_shell == doctest::Approx(outer / n).epsilon(1e-12));
          const double full = inside + inner + outer;
          CHECK(b.scanned_share == doctest::Approx(engine.neighbor_list().neighbors.size() / full).epsilon(1e-12));
          CHECK(b.scanned_share < 1);  // the pairs within a tile are listed once
          double near_inner = 0, near_outer = 0;
          if (!periodic)
            for (const double y : p.y)
              for (const double gap : {y - 0.5, box.ly - y - 0.5}) {
                if (gap < 0.5 * skin)
                  ++near_inner;
                else if (gap < skin)
                  ++near_outer;
              }
          CHECK(b.walls_inner == doctest::Approx(near_inner / n).epsilon(1e-12));
          CHECK(b.walls_outer == doctest::Approx(near_outer / n).epsilon(1e-12));
          walls_seen += near_inner + near_outer;
        }
        CHECK(checked == 8);
        CHECK((walls_seen > 0) == !periodic);
      };
      if (periodic)
        check_builds(scene.periodic_box());
      else
        check_builds(scene.thermal_box());
    }
}

TEST_CASE("the adapted skin's pair density is the disk-weighted density") {
  // Points uniform at density rho: the pairs per disk per unit area are rho, up to the
  // Poisson scatter of the squares' counts (~1% here). Put in half the box, the same points
  // see twice the density: it is weighted by the disks, not by the area.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Box box{120, 90, false};
  const std::size_t n = 20000;
  std::vector<double> x(n), y(n), y_half(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = box.lx * u01(gen);
    y[i] = box.ly * u01(gen);
    y_half[i] = 0.5 * y[i];
  }
  const double rho = n / box.area();
  // On the grids of the cutoffs a list is built with, whose squares are 2-4 cells of
  // 1-1.6 a side (the box's width is not a whole number of squares for most).
  for (const double cell_size : {1.05, 1.3, 1.6, 2.2}) {
    INFO("rho " << rho << ", cell size " << cell_size);
    CHECK(pair_density(x, y, box, cell_size) == doctest::Approx(rho).epsilon(0.05));
    CHECK(pair_density(x, y_half, box, cell_size) == doctest::Approx(2 * rho).epsilon(0.05));
  }
  CHECK(pair_density({1.0}, {1.0}, box, 1.3) == 0);
}

TEST_CASE("cell list and k-d tree give bitwise identical trajectories") {
  // Rows are sorted by j in both, so the force sums run in the same order.
  const std::uint64_t steps = 5000;
  for (const bool periodic : {false, true}) {
    std::uint64_t digest[2], builds[2], contacts[2];
    for (int k = 0; k < 2; ++k) {
      const SmallScene scene = dense_scene(methods[k]);
      INFO("seed " << scene.seed << (periodic ? " periodic" : " thermal"));
      if (periodic) {
        auto e = scene.periodic_box();
        e.run(steps);
        digest[k] = state_digest(e.particles(), e.settings().box, e.steps());
        builds[k] = e.ledger().neighbor_builds;
        contacts[k] = e.ledger().pairs.contacts_begun;
      } else {
        auto e = scene.thermal_box();
        e.run(steps);
        digest[k] = state_digest(e.particles(), e.settings().box, e.steps());
        builds[k] = e.ledger().neighbor_builds;
        contacts[k] = e.ledger().pairs.contacts_begun;
      }
    }
    std::printf("%s, %llu steps: cell_list %s, kd_tree %s (%llu builds, %llu contacts)\n",
                periodic ? "periodic" : "thermal", (unsigned long long)steps, hex_digest(digest[0]).c_str(),
                hex_digest(digest[1]).c_str(), (unsigned long long)builds[0], (unsigned long long)contacts[0]);
    INFO((periodic ? "periodic" : "thermal") << " cell_list " << hex_digest(digest[0]) << " kd_tree "
                                             << hex_digest(digest[1]));
    CHECK(digest[0] == digest[1]);
    CHECK(builds[0] == builds[1]);
    CHECK(contacts[0] == contacts[1]);
    CHECK(contacts[0] > 100);
  }
}

TEST_CASE("reordering at every rebuild keeps particle identities") {
  SmallScene scene = dense_scene(NeighborMethod::cell_list);
  INFO("seed " << scene.seed);
  auto run_with = [&](int reorder_every, std::uint64_t steps) {
    DemSettings s = scene.settings();
    s.reorder_every = reorder_every;
    ThermalBox e(s, scene.law(), scene.initial(), thermal_bottom(scene.wall_temperature, scene.seed),
                 elastic_top(scene.ly));
    e.run(steps);
    return e;
  };

  auto reordered = run_with(1, 3000);
  const Particles& p = reordered.particles();
  std::vector<std::uint32_t> ids = p.id;
  const bool moved = !std::is_sorted(ids.begin(), ids.end());
  std::sort(ids.begin(), ids.end());
  std::size_t wrong = 0;
  for (std::uint32_t k = 0; k < ids.size(); ++k) wrong += ids[k] != k;
  INFO("builds " << reordered.ledger().neighbor_builds);
  CHECK(p.size() == scene.n);
  CHECK(wrong == 0);
  CHECK(moved);  // otherwise the permutation check above is vacuous
  CHECK(reordered.ledger().neighbor_builds > 20);

  // Over a short run (before round-off differences from the changed summation order can
  // grow) each id must be where the same disk is in an unreordered run.
  auto a = run_with(1, 300), b = run_with(0, 300);
  std::vector<double> ax(scene.n), ay(scene.n);
  for (std::size_t i = 0; i < scene.n; ++i) {
    ax[a.particles().id[i]] = Box::wrap(a.particles().x[i], scene.lx);
    ay[a.particles().id[i]] = a.particles().y[i];
  }
  double worst = 0;
  for (std::size_t i = 0; i < scene.n; ++i) {
    REQUIRE(b.particles().id[i] == i);
    double dx = Box::minimum_image(ax[i] - b.particles().x[i], scene.lx);
    worst = std::max({worst, std::abs(dx), std::abs(ay[i] - b.particles().y[i])});
  }
  std::printf("reorder_every 1 vs 0 after 300 steps (%llu builds): worst position difference by id %.3e\n",
              (unsigned long long)a.ledger().neighbor_builds, worst);
  INFO("builds " << a.ledger().neighbor_builds << ", worst position difference by id " << worst);
  CHECK(a.ledger().neighbor_builds > 2);
  CHECK(worst < 1e-9);
}
