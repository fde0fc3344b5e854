#pragma once
// The wall rules a scene can name: the one list to extend when a rule is added. The DEM
// takes the rule's type as a template argument (with_wall_rule picks it from a name); the
// event-driven engine holds any of them (AnyWallRule). Scenes list the names in --help
// and refuse others from this list.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include "shaker/walls/wall_rules.hpp"

namespace shaker {

using RegisteredWallRules = std::tuple<SpecularRule, ThermalRule, VibratingRule>;

template <class Tuple>
struct VariantOf;
template <WallRule... Rules>
struct VariantOf<std::tuple<Rules...>> {
  using type = std::variant<Rules...>;
};
using AnyWallRule = VariantOf<RegisteredWallRules>::type;

// "elastic, thermal, vibrating": for help texts and messages.
inline std::string wall_rule_names() {
  std::string names;
  std::apply([&](auto... rule) { ((names += (names.empty() ? "" : ", ") + std::string(rule.name)), ...); },
             RegisteredWallRules{});
  return names;
}

inline bool is_wall_rule_name(std::string_view name) {
  return std::apply([&](auto... rule) { return ((name == rule.name) || ...); }, RegisteredWallRules{});
}

// f(std::type_identity<Rule>{}) for the rule called `name` (f is instantiated for every
// registered rule); throws std::invalid_argument for a name that is not registered.
template <class F>
auto with_wall_rule(std::string_view name, F&& f) {
  std::optional<std::invoke_result_t<F, std::type_identity<SpecularRule>>> out;
  std::apply([&](auto... rule) { ((name == rule.name ? void(out.emplace(f(std::type_identity<decltype(rule)>{}))) : void()), ...); },
             RegisteredWallRules{});
  if (!out)
    throw std::invalid_argument("unknown wall rule '" + std::string(name) + "' (known: " + wall_rule_names() + ")");
  return std::move(*out);
}

// The rule called `name` with the scene's parameters, checked.
inline AnyWallRule make_wall_rule(std::string_view name, const WallParameters& p) {
  return with_wall_rule(name, [&](auto type) -> AnyWallRule {
    const auto rule = decltype(type)::type::from(p);
    rule.check();
    return rule;
  });
}

inline std::string_view name_of(const AnyWallRule& rule) {
  return std::visit([](const auto& r) -> std::string_view { return r.name; }, rule);
}

}  // namespace shaker
