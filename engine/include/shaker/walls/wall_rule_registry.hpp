#pragma once
// The wall rules a scene can name: the one list to extend when a rule is added. The DEM
// takes the rule's type as a template argument (with_wall_rule picks it from a name); the
// event-driven engine holds any of them (AnyWallRule). Scenes list the names in --help
// and refuse others from this list.
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>

#include "shaker/util/named_types.hpp"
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

using WallRuleNames = NamedTypes<RegisteredWallRules>;

// "elastic, thermal, vibrating": for help texts and messages.
inline std::string wall_rule_names() { return WallRuleNames::names(); }

inline bool is_wall_rule_name(std::string_view name) { return WallRuleNames::has(name); }

// f(std::type_identity<Rule>{}) for the rule called `name` (f is instantiated for every
// registered rule); throws std::invalid_argument for a name that is not registered.
template <class F>
auto with_wall_rule(std::string_view name, F&& f) {
  return WallRuleNames::with(name, "wall rule", std::forward<F>(f));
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
