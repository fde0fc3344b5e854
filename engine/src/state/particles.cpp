#include "shaker/state/particles.hpp"

namespace shaker {

namespace {
template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& new_to_old, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) scratch[i] = a[new_to_old[i]];
  a.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  std::vector<double> scratch;
  for (auto* a : {&x, &y, &vx, &vy, &fx, &fy}) permute_array(*a, new_to_old, scratch);
  std::vector<std::uint32_t> id_scratch;
  permute_array(id, new_to_old, id_scratch);
}

}  // namespace shaker
