#pragma once
// The names of a run's particle snapshots, /snapshots/000000 on, one group each: where the
// snapshot observer writes them, a resumed run drops those after its checkpoint, and a
// starting state is read from the last (observe/snapshots.hpp, init/state_file.hpp).
#include <cstddef>
#include <cstdio>
#include <string>

#include "shaker/io/h5_file.hpp"

namespace shaker {

// The group of a run's k-th particle snapshot.
inline std::string snapshot_path(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshots/%06zu", k);
  return name;
}

// How many snapshot groups `file` holds in an unbroken run from the first-th on.
inline std::size_t snapshots_from(hid_t file, std::size_t first) {
  if (!h5::exists(file, "/snapshots")) return 0;
  std::size_t k = first;
  while (h5::exists(file, snapshot_path(k))) ++k;
  return k - first;
}

}  // namespace shaker
