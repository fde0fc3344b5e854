#include "shaker/io/checkpoint_validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "shaker/ed/cell_grid.hpp"
#include "shaker/ed/free_flight.hpp"
#include "shaker/ed/event.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/util/number_text.hpp"

namespace shaker {

namespace {

// Round-off a saved position may carry beyond the bound it obeys exactly in arithmetic:
// far above what a run accumulates (~1e-13 per operation at |x| ~ 1e3), far below
// anything that changes which disks can meet.
constexpr double position_tolerance = 1e-6;

std::string num(double v) { return shortest_text(v); }

template <class T>
std::string entry(const char* name, std::size_t i, T value) {
  if constexpr (std::is_floating_point_v<T>)
    return std::string(name) + "[" + std::to_string(i) + "] = " + num(value);
  else
    return std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(value);
}

// Runs the checks in order up to the first that finds a problem, and returns it.
template <class... Checks>
std::string first_problem(Checks&&... checks) {
  std::string problem;
  (void)((problem = checks(), problem.empty()) && ...);
  return problem;
}

std::string length_problem(std::initializer_list<std::pair<const char*, std::size_t>> sizes, std::size_t n,
                           const char* per = "one per disk") {
  for (const auto& [name, size] : sizes)
    if (size != n)
      return std::string(name) + " has " + std::to_string(size) + " values, expected " + std::to_string(n) + " (" +
             per + ")";
  return "";
}

std::string finite_problem(std::initializer_list<std::pair<const char*, const std::vector<double>*>> arrays) {
  for (const auto& [name, values] : arrays)
    for (std::size_t i = 0; i < values->size(); ++i)
      if (!std::isfinite((*values)[i])) return entry(name, i, (*values)[i]) + " is not finite";
  return "";
}

std::string permutation_problem(const std::vector<std::uint32_t>& id) {
  std::vector<std::size_t> first(id.size(), id.size());
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (id[i] >= id.size())
      return entry("id", i, id[i]) + " is not below the " + std::to_string(id.size()) + " disks";
    if (first[id[i]] < id.size()) return entry("id", i, id[i]) + " repeats id[" + std::to_string(first[id[i]]) + "]";
    first[id[i]] = i;
  }
  return "";
}

std::string disk_count_problem(std::size_t n) {
  if (n == 0) return "it holds no disks";
  // Disk indices are 32 bits, and the event-driven engine reserves the top few.
  if (n >= ed::first_special_partner) return std::to_string(n) + " disks are more than 32-bit indices allow";
  return "";
}

// The compressed-row structure, what the force loop indexes with.
std::string list_problem(const NeighborList& list, std::size_t n) {
  const auto& offsets = list.offsets;
  const auto& neighbors = list.neighbors;
  if (offsets[0] != 0) return entry("list_offsets", 0, offsets[0]) + ", expected 0";
  for (std::size_t i = 0; i < n; ++i)
    if (offsets[i + 1] < offsets[i])
      return entry("list_offsets", i + 1, offsets[i + 1]) + " is below list_offsets[" + std::to_string(i) +
             "] = " + std::to_string(offsets[i]);
  if (offsets[n] != neighbors.size())
    return entry("list_offsets", n, offsets[n]) + ", but list_neighbors has " + std::to_string(neighbors.size()) +
           " entries";
  if (!(std::isfinite(list.cutoff) && list.cutoff > 1))
    return "list_cutoff = " + num(list.cutoff) + " is not a finite distance above contact (1)";
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t m = offsets[i]; m < offsets[i + 1]; ++m) {
      const std::uint32_t j = neighbors[m];
      if (j >= n)
        return entry("list_neighbors", m, j) + " (row " + std::to_string(i) + ") is not below the " +
               std::to_string(n) + " disks";
      if (j == i) return entry("list_neighbors", m, j) + " makes disk " + std::to_string(i) + " its own neighbor";
      if (m > offsets[i] && j <= neighbors[m - 1])
        return entry("list_neighbors", m, j) + " breaks the increasing order of row " + std::to_string(i);
    }
  // Each pair in both rows, or the two disks would feel different forces; but a pair in
  // one tile of the sweep may be in its lower disk's row alone (once_within_tiles.hpp).
  const std::size_t tile = TileSweep::disks_per_tile;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t m = offsets[i]; m < offsets[i + 1]; ++m) {
      const std::uint32_t j = neighbors[m];
      if (i < j && in_one_tile(i, j, tile)) continue;
      const auto row_begin = neighbors.begin() + offsets[j], row_end = neighbors.begin() + offsets[j + 1];
      if (!std::binary_search(row_begin, row_end, i))
        return "list_neighbors: row " + std::to_string(i) + " lists disk " + std::to_string(j) + ", but row " +
               std::to_string(j) + " does not list disk " + std::to_string(i);
    }
  return "";
}

// Values a state holds for every list entry, or for none (the scene keeps no such state);
// `why_bad(v)` says what is wrong with a value, nullptr if nothing.
template <class T, class WhyBad>
std::string per_entry_problem(const char* name, const std::vector<T>& values, std::size_t entries, WhyBad why_bad) {
  if (!values.empty() && values.size() != entries)
    return std::string(name) + " has " + std::to_string(values.size()) + " values, expected 0 or " +
           std::to_string(entries) + " (one per list entry)";
  for (std::size_t m = 0; m < values.size(); ++m)
    if (const char* why = why_bad(values[m])) return entry(name, m, values[m]) + why;
  return "";
}

// Empty when the scene counts no collisions.
std::string contact_flags_problem(const std::vector<std::uint8_t>& flags, std::size_t entries) {
  return per_entry_problem("contact_flags", flags, entries,
                           [](std::uint8_t f) { return f > 1 ? " is neither 0 nor 1" : nullptr; });
}

// The contact law's columns, one value per list entry (their values are the law's to
// judge: the engine refuses those it would not have written).
std::string contact_history_problem(const DemState& s) {
  for (const auto& [name, column] : s.contact_history)
    if (column.size() != s.list.neighbors.size())
      return name + " has " + std::to_string(column.size()) + " values, expected " +
             std::to_string(s.list.neighbors.size()) + " (one per list entry)";
  return "";
}

// The engine keeps displacement_bound >= every disk's distance from where it was at the
// list build; a disk beyond it may have met a disk the list does not hold.
std::string displacement_problem(const DemState& s) {
  const double bound = s.displacement_bound;
  if (!(std::isfinite(bound) && bound >= 0)) return "displacement_bound = " + num(bound) + " is not a distance";
  const Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - s.x_ref[i], dy = p.y[i] - s.y_ref[i];
    const double d = std::sqrt(dx * dx + dy * dy);
    if (!(d <= bound + position_tolerance))
      return "disk " + std::to_string(i) + " is " + num(d) +
             " from its position at the last list build (x_ref, y_ref), beyond displacement_bound = " + num(bound);
  }
  return "";
}

std::string range_problem(const char* name, const std::vector<double>& v, double lo, double hi) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] >= lo && v[i] <= hi)) return entry(name, i, v[i]) + " is outside [" + num(lo) + ", " + num(hi) + "]";
  return "";
}

std::string walls_problem(const char* name, const std::vector<double>& y, double ly) {
  return range_problem(name, y, 0.5 - position_tolerance, ly - 0.5 + position_tolerance);
}

// The list the settings' builder makes from the reference positions: the saved one, if
// it was built there (a list missing a pair would miss its contacts).
std::string rebuilt_list_problem(const DemState& s, const DemSettings& settings) {
  Particles at_build;
  at_build.resize(s.particles.size());
  at_build.x = s.x_ref;
  at_build.y = s.y_ref;
  NeighborList rebuilt;
  build_neighbor_list(settings.neighbor_method, at_build, settings.box, settings.cutoff(), rebuilt, nullptr,
                      TileSweep::disks_per_tile);
  // In the engine's form (a format 1 state lists every pair twice: checkpoint_formats.hpp).
  NeighborList saved = s.list;
  list_once_within_tiles(saved, TileSweep::disks_per_tile);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto row = [i](const NeighborList& l) {
      return std::vector<std::uint32_t>(l.neighbors.begin() + l.offsets[i], l.neighbors.begin() + l.offsets[i + 1]);
    };
    const auto entries = [i](const NeighborList& l) { return std::to_string(l.offsets[i + 1] - l.offsets[i]); };
    if (row(saved) != row(rebuilt))
      return "row " + std::to_string(i) + " of the neighbor list (" + entries(saved) +
             " entries) is not the list its reference positions give (" + entries(rebuilt) + " entries)";
  }
  return "";
}

std::string dem_fit_problem(const DemState& s, const DemSettings& settings) {
  const Box& box = settings.box;
  const Ledger& l = s.ledger;
  return first_problem(
      [&]() -> std::string {
        // The engine sets time = steps * dt after every step.
        const double expected = static_cast<double>(l.steps) * settings.dt;
        if (l.time == expected) return "";
        return "ledger time " + num(l.time) + " is not steps * dt = " + std::to_string(l.steps) + " * " +
               num(settings.dt) + " = " + num(expected);
      },
      [&]() -> std::string {
        if (s.list.cutoff == settings.cutoff()) return "";
        return "list_cutoff = " + num(s.list.cutoff) + ", but the skin " + num(settings.skin) + " and the contact reach " +
               num(settings.contact_reach) + " give " + num(settings.cutoff());
      },
      [&]() -> std::string {
        // After every step the bound is at most skin / 2, or the list was rebuilt.
        if (s.displacement_bound <= 0.5 * settings.skin) return "";
        return "displacement_bound = " + num(s.displacement_bound) + " exceeds half the skin, " +
               num(0.5 * settings.skin) + " (the list would have been rebuilt)";
      },
      // Positions are wrapped into the box at list builds only (Box::wrap rounds to within
      // an ulp of the box, either side); in between they drift within the bound above.
      [&] { return range_problem("x_ref", s.x_ref, -position_tolerance, box.lx + position_tolerance); },
      [&] {
        return box.periodic_y ? range_problem("y_ref", s.y_ref, -position_tolerance, box.ly + position_tolerance)
                              : walls_problem("y_ref", s.y_ref, box.ly);
      },
      [&] { return box.periodic_y ? std::string() : walls_problem("y", s.particles.y, box.ly); },
      [&] { return rebuilt_list_problem(s, settings); });
}

// Each disk's next event, predicted from its current flight and no later than its cell
// exit: a disk without it would never change cells.
std::string pending_event_problem(const EdState& s) {
  const std::size_t n = s.x.size();
  std::vector<bool> found(n, false);
  for (const ed::Event& e : s.queue)
    if (e.i < n && e.stamp_i == s.stamp[e.i] && e.time <= s.exit_time[e.i]) found[e.i] = true;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(s.exit_time[i]) && !found[i])
      return "disk " + std::to_string(i) + " has no pending event by its exit_time " + num(s.exit_time[i]);
  return "";
}

std::string queue_problem(const EdState& s) {
  const std::size_t n = s.x.size();
  const double now = s.ledger.time;
  for (std::size_t k = 0; k < s.queue.size(); ++k) {
    const ed::Event& e = s.queue[k];
    const std::string which = "queue entry " + std::to_string(k);
    // Every event due by the engine's time has been processed; never for a disk at rest.
    if (!(e.time >= now))
      return which + ": event_time " + num(e.time) + " is not a time from the engine's " + num(now) + " on";
    if (e.i >= n)
      return which + ": event_i " + std::to_string(e.i) + " is not below the " + std::to_string(n) + " disks";
    if (e.is_pair() && (e.partner >= n || e.partner == e.i))
      return which + ": event_partner " + std::to_string(e.partner) + " is neither another of the " +
             std::to_string(n) + " disks nor a wall or cell exit";
  }
  return "";
}

// Each disk's earliest contact: none, or another disk at a time from the engine's on.
std::string contacts_problem(const EdState& s) {
  const std::size_t n = s.x.size();
  if (s.pair_time.empty()) return "";  // a format 1 state (checkpoint_formats.hpp)
  if (const std::string problem = length_problem(
          {{"pair_time", s.pair_time.size()}, {"pair_partner", s.pair_partner.size()}, {"pair_stamp", s.pair_stamp.size()}},
          n);
      !problem.empty())
    return problem;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t j = s.pair_partner[i];
    if (j == ed::CellGrid::none) continue;
    if (j >= n || j == i)
      return entry("pair_partner", i, j) + " is neither another of the " + std::to_string(n) + " disks nor none";
    if (!(s.pair_time[i] >= s.ledger.time))
      return entry("pair_time", i, s.pair_time[i]) + " is not a time from the engine's " + num(s.ledger.time) + " on";
  }
  return "";
}

std::string ed_counts_problem(const EdState& s) {
  const Ledger& l = s.ledger;
  const EdEventCounts& c = s.counts;
  if (l.steps != 0 || l.neighbor_builds != 0)
    return "the ledger counts " + std::to_string(l.steps) + " steps and " + std::to_string(l.neighbor_builds) +
           " neighbor builds; the event-driven engine makes none";
  const std::uint64_t processed =
      l.pairs.contacts_begun + l.bottom_wall_hits + l.top_wall_hits + c.cell_exits + c.grazes;
  if (c.events != processed)
    return "counts: " + std::to_string(c.events) +
           " events, but collisions, wall hits, cell exits and grazes add up to " + std::to_string(processed);
  if (c.made_elastic > l.pairs.contacts_begun)
    return "counts: " + std::to_string(c.made_elastic) + " collisions made elastic, of " +
           std::to_string(l.pairs.contacts_begun) + " collisions";
  if (s.events_at_mark > c.events)
    return "counts: events at the stall mark " + std::to_string(s.events_at_mark) + " exceed the events " +
           std::to_string(c.events);
  if (!(s.stall_mark >= 0 && s.stall_mark <= l.time))
    return "stall_mark = " + num(s.stall_mark) + " is outside [0, " + num(l.time) + "]";
  for (const auto& [name, hits, counted] : {std::tuple{"bottom", &s.bottom_hits, l.bottom_wall_hits},
                                            std::tuple{"top", &s.top_hits, l.top_wall_hits}}) {
    std::uint64_t sum = 0;
    for (const std::uint64_t h : *hits) sum += h;
    if (sum != counted)
      return std::string(name) + "_hits add up to " + std::to_string(sum) + ", but the ledger counts " +
             std::to_string(counted) + " " + name + " wall hits";
  }
  return "";
}

std::string ed_times_problem(const EdState& s) {
  const double now = s.ledger.time;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!(s.t[i] >= 0 && s.t[i] <= now)) return entry("t", i, s.t[i]) + " is outside [0, " + num(now) + "]";
    // Infinite when the disk is at rest in a box with walls.
    if (!(s.exit_time[i] >= now))
      return entry("exit_time", i, s.exit_time[i]) + " is not a time from the engine's " + num(now) + " on";
    // -infinity until the disk's first collision.
    if (!(s.last_collision[i] <= now))
      return entry("last_collision", i, s.last_collision[i]) + " is not a time up to the engine's " + num(now);
  }
  return "";
}

// Disks at the engine's time, on the settings' grid: inside their cells, between the
// walls, apart.
std::string ed_fit_problem(const EdState& s, const EdSettings& settings) {
  const Box& box = settings.box;
  const ed::CellGrid grid(box, settings.cell_side);
  const std::size_t n = s.x.size();
  const auto cells = static_cast<std::uint64_t>(grid.nx()) * static_cast<std::uint64_t>(grid.ny());
  for (std::size_t i = 0; i < n; ++i)
    if (s.cell[i] >= cells)
      return entry("cell", i, s.cell[i]) + " is not one of the " + std::to_string(cells) + " cells";
  for (std::size_t k = 0; k < s.queue.size(); ++k)
    if (box.periodic_y && (s.queue[k].partner == ed::bottom_wall || s.queue[k].partner == ed::top_wall))
      return "queue entry " + std::to_string(k) + " is a wall hit, in a box periodic in y";
  const double tol = position_tolerance;
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = grid.column(s.cell[i]), cy = grid.row(s.cell[i]);
    if (!(s.x[i] >= grid.x_lo(cx) - tol && s.x[i] <= grid.x_hi(cx) + tol && s.y[i] >= grid.y_lo(cy) - tol &&
          s.y[i] <= grid.y_hi(cy) + tol))
      return "disk " + std::to_string(i) + " at (" + num(s.x[i]) + ", " + num(s.y[i]) + ") is outside its cell " +
             std::to_string(s.cell[i]);
    if (!box.periodic_y && !(s.y[i] >= 0.5 - tol && s.y[i] <= box.ly - 0.5 + tol))
      return entry("y", i, s.y[i]) + " puts the disk through a wall";
  }
  ed::CellGrid placed = grid;
  placed.assign(s.x, s.y);
  for (std::uint32_t i = 0; i < n; ++i)
    if (placed.cell_of(i) != s.cell[i]) placed.move(i, s.cell[i]);
  const double now = s.ledger.time;
  const double closest2 = (1 - tol) * (1 - tol);
  std::string problem;
  for (std::uint32_t i = 0; i < n && problem.empty(); ++i)
    placed.for_each_near(i, [&](std::uint32_t j) {
      if (j <= i || !problem.empty()) return;
      const auto x_now = [&](std::uint32_t k) { return ed::flown(s.x[k], s.vx[k], settings.gravity.gx, now - s.t[k]); };
      const auto y_now = [&](std::uint32_t k) { return ed::flown(s.y[k], s.vy[k], settings.gravity.gy, now - s.t[k]); };
      const double r2 = box.separation(x_now(i) - x_now(j), y_now(i) - y_now(j)).squared();
      if (r2 < closest2)
        problem = "disks " + std::to_string(i) + " and " + std::to_string(j) + " overlap (distance " +
                  num(std::sqrt(r2)) + " at t = " + num(now) + ")";
    });
  return problem;
}

}  // namespace

std::string ledger_problem(const Ledger& l) {
  const std::pair<const char*, double> values[] = {{"time", l.time},
                                                   {"dissipated_energy", l.pairs.dissipated_energy},
                                                   {"virial_xx_time_integral", l.pairs.virial_xx_time_integral},
                                                   {"virial_yy_time_integral", l.pairs.virial_yy_time_integral},
                                                   {"bottom_wall_injected", l.bottom_wall_injected},
                                                   {"top_wall_injected", l.top_wall_injected},
                                                   {"bottom_wall_impulse", l.bottom_wall_impulse},
                                                   {"top_wall_impulse", l.top_wall_impulse},
                                                   {"body_force_work", l.body_force_work}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) return std::string("ledger ") + name + " = " + num(v) + " is not finite";
  if (l.time < 0) return "ledger time = " + num(l.time) + " is negative";
  if (l.bottom_wall_impulse < 0 || l.top_wall_impulse < 0)
    return "ledger wall impulses " + num(l.bottom_wall_impulse) + ", " + num(l.top_wall_impulse) +
           " are not both non-negative";
  return "";
}

std::string dem_state_problem(const DemState& s) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  return first_problem(
      [&] { return disk_count_problem(n); },
      [&] {
        return length_problem({{"y", p.y.size()}, {"vx", p.vx.size()}, {"vy", p.vy.size()}, {"fx", p.fx.size()},
                               {"fy", p.fy.size()}, {"id", p.id.size()}, {"x_ref", s.x_ref.size()},
                               {"y_ref", s.y_ref.size()}},
                              n);
      },
      [&] { return length_problem({{"list_offsets", s.list.offsets.size()}}, n + 1, "one per disk, and one more"); },
      [&] {
        return finite_problem({{"x", &p.x}, {"y", &p.y}, {"vx", &p.vx}, {"vy", &p.vy}, {"fx", &p.fx}, {"fy", &p.fy},
                               {"x_ref", &s.x_ref}, {"y_ref", &s.y_ref}});
      },
      [&] { return permutation_problem(p.id); },
      [&] { return list_problem(s.list, n); },
      [&] { return contact_flags_problem(s.contact_flags, s.list.neighbors.size()); },
      [&] { return contact_history_problem(s); },
      [&] { return displacement_problem(s); },
      [&] { return ledger_problem(s.ledger); },
      [&]() -> std::string {
        // The counts are of the full list (each pair in both rows), whatever the saved form.
        const std::size_t full = full_list_entries(s.list, TileSweep::disks_per_tile);
        if (s.entries_within_base <= s.entries_within_mid && s.entries_within_mid <= full) return "";
        return "entries_within_base = " + std::to_string(s.entries_within_base) + " and entries_within_mid = " +
               std::to_string(s.entries_within_mid) + " do not nest within the list's " + std::to_string(full) +
               " entries (each pair counted in both rows)";
      },
      [&]() -> std::string {
        if (s.last_build_step <= s.ledger.steps) return "";
        return "last_build_step = " + std::to_string(s.last_build_step) + " is after the ledger's step " +
               std::to_string(s.ledger.steps);
      });
}

std::string dem_state_problem(const DemState& s, const DemSettings& settings) {
  // An adapted skin is the saved list's; the settings' is only the first list's.
  DemSettings present = settings;
  if (settings.adapt_skin) present.skin = saved_list_skin(s.skin, s.list.cutoff, settings.contact_reach);
  return first_problem([&] { return dem_state_problem(s); },
                       [&]() -> std::string {
                         if (!settings.adapt_skin || (present.skin > 0 && present.skin <= present.largest_skin()))
                           return "";
                         return "the adapted skin " + num(present.skin) + " is outside (0, " +
                                num(present.largest_skin()) + "], the skins this box allows";
                       },
                       [&] { return dem_fit_problem(s, present); });
}

std::string ed_state_problem(const EdState& s) {
  const std::size_t n = s.x.size();
  return first_problem(
      [&] { return disk_count_problem(n); },
      [&] {
        return length_problem({{"y", s.y.size()}, {"vx", s.vx.size()}, {"vy", s.vy.size()}, {"t", s.t.size()},
                               {"exit_time", s.exit_time.size()}, {"id", s.id.size()}, {"stamp", s.stamp.size()},
                               {"cell", s.cell.size()}, {"last_collision", s.last_collision.size()},
                               {"bottom_hits", s.bottom_hits.size()}, {"top_hits", s.top_hits.size()}},
                              n);
      },
      [&] { return finite_problem({{"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"t", &s.t}}); },
      [&] { return ledger_problem(s.ledger); },
      [&] { return ed_times_problem(s); },
      [&] { return permutation_problem(s.id); },
      [&] { return queue_problem(s); },
      [&] { return pending_event_problem(s); },
      [&] { return contacts_problem(s); },
      [&] { return ed_counts_problem(s); });
}

std::string ed_state_problem(const EdState& s, const EdSettings& settings) {
  return first_problem([&] { return ed_state_problem(s); }, [&] { return ed_fit_problem(s, validated(settings)); });
}

}  // namespace shaker
