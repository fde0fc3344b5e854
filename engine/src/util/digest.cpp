#include "shaker/util/digest.hpp"

#include <cstdio>
#include <vector>

#include <xxhash.h>

namespace shaker {

std::uint64_t state_digest(const Particles& p, const Box& box, std::uint64_t steps) {
  std::vector<double> by_id(4 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    double* row = &by_id[4 * p.id[i]];
    row[0] = box.wrap_x(p.x[i]);
    row[1] = box.wrap_y(p.y[i]);
    row[2] = p.vx[i];
    row[3] = p.vy[i];
  }
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  XXH3_64bits_update(state, &steps, sizeof steps);
  XXH3_64bits_update(state, by_id.data(), by_id.size() * sizeof(double));
  const std::uint64_t h = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  return h;
}

std::string hex_digest(std::uint64_t digest) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(digest));
  return buf;
}

}  // namespace shaker
