#pragma once
// The numerics of the soft-disk engine (dem_engine.hpp): box, time step, neighbor list,
// and the watchdog's overlap limit. The contact law is the engine's (a template argument).
#include <algorithm>

#include "shaker/dem/rank_transport.hpp"
#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/state/box.hpp"

namespace shaker {

struct DemSettings {
  Box box;
  double dt = 0;
  double skin = 0.3;  // with adapt_skin, the first list's; the engine's settings() give the present one
  // Each list build chooses the next skin from how soon the fastest disks forced it
  // (neighbor/adaptive_skin.hpp).
  bool adapt_skin = false;
  // How far beyond touching a contact may begin: the contact law's reach_limit (0 for a
  // law without hard-disk matching). The list looks that much farther.
  double contact_reach = 0;
  NeighborMethod neighbor_method = NeighborMethod::cell_list;
  int reorder_every = 10;  // neighbor builds between reorderings by cell; 0 = never
  // Each step scans only the list entries within a shell of touching, pruned again before
  // a disk can have crossed half of it (pruned_entries.hpp): the same trajectory as
  // scanning every entry, for less. < 0: the shell chosen by the cost model; 0: every
  // entry scanned; > 0: this shell (diameters).
  double prune_shell = -1;
  // The watchdog stops the run when two disks overlap by more than this (diameters): past
  // it a third disk can be pushed into the pair, and disks can pass through each other.
  double overlap_limit = 0.5;
  // The ranks one system is divided over (tile_ranks.hpp), or none: this process steps
  // every disk. Not owned; it outlives the engine.
  RankTransport* ranks = nullptr;

  // The neighbor list's cutoff: every pair that can be in contact before the next build.
  double cutoff() const { return 1 + contact_reach + skin; }
  // The widest skin the box allows: three cells of the cutoff across each periodic side.
  double largest_skin() const {
    const double side = box.periodic_y ? std::min(box.lx, box.ly) : box.lx;
    return side / 3 - 1 - contact_reach;
  }
};

}  // namespace shaker
