#pragma once
// The contact laws a scene can name with --contact-law: the one list to extend when a law
// is added. The DEM takes the law's type as a template argument; with_contact_law picks it
// from a name. Scenes, shaker-eos and the benchmarks list the names from here and refuse
// others.
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "shaker/contact/hertz_spring_dashpot.hpp"
#include "shaker/contact/linear_spring_dashpot.hpp"
#include "shaker/contact/matched_spring_dashpot.hpp"
#include "shaker/util/named_types.hpp"

namespace shaker {

using RegisteredContactLaws = std::tuple<LinearSpringDashpot, MatchedSpringDashpot, HertzSpringDashpot>;

using ContactLawNames = NamedTypes<RegisteredContactLaws>;

// "linear, matched, hertz": for help texts and messages.
inline std::string contact_law_names() { return ContactLawNames::names(); }

inline bool is_contact_law_name(std::string_view name) { return ContactLawNames::has(name); }

// f(std::type_identity<Law>{}) for the law called `name` (f is instantiated for every
// registered law); throws std::invalid_argument for a name that is not registered.
template <class F>
auto with_contact_law(std::string_view name, F&& f) {
  return ContactLawNames::with(name, "contact law", std::forward<F>(f));
}

}  // namespace shaker
