#pragma once
// The contact laws a scene can name with --contact-law: the one list to extend when a law
// is added. The DEM takes the law's type as a template argument; with_contact_law picks it
// from a name. Scenes, shaker-eos and the benchmarks list the names from here and refuse
// others.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "shaker/contact/hertz_spring_dashpot.hpp"
#include "shaker/contact/linear_spring_dashpot.hpp"
#include "shaker/contact/matched_spring_dashpot.hpp"

namespace shaker {

using RegisteredContactLaws = std::tuple<LinearSpringDashpot, MatchedSpringDashpot, HertzSpringDashpot>;

// "linear, matched, hertz": for help texts and messages.
inline std::string contact_law_names() {
  std::string names;
  std::apply([&](auto... law) { ((names += (names.empty() ? "" : ", ") + std::string(law.name)), ...); },
             RegisteredContactLaws{});
  return names;
}

inline bool is_contact_law_name(std::string_view name) {
  return std::apply([&](auto... law) { return ((name == law.name) || ...); }, RegisteredContactLaws{});
}

// f(std::type_identity<Law>{}) for the law called `name` (f is instantiated for every
// registered law); throws std::invalid_argument for a name that is not registered.
template <class F>
auto with_contact_law(std::string_view name, F&& f) {
  std::optional<std::invoke_result_t<F, std::type_identity<LinearSpringDashpot>>> out;
  std::apply(
      [&](auto... law) {
        ((name == law.name ? void(out.emplace(f(std::type_identity<decltype(law)>{}))) : void()), ...);
      },
      RegisteredContactLaws{});
  if (!out)
    throw std::invalid_argument("unknown contact law '" + std::string(name) + "' (known: " + contact_law_names() + ")");
  return std::move(*out);
}

}  // namespace shaker
