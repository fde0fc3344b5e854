#pragma once
// Uniform body force (gravity, in any direction: the tilted-table generalisation of the
// paper). NoBodyForce compiles to nothing in the kick.
#include <concepts>
#include <type_traits>

namespace shaker {

struct NoBodyForce {};

struct UniformGravity {
  double gx = 0;
  double gy = 0;
};

template <class F>
inline constexpr bool has_body_force = !std::is_same_v<F, NoBodyForce>;

// What the DEM's kick takes: no force, or a uniform acceleration (gx, gy).
template <class F>
concept BodyForceField = !has_body_force<F> || requires(const F f) {
  { f.gx } -> std::convertible_to<double>;
  { f.gy } -> std::convertible_to<double>;
};

}  // namespace shaker
