#pragma once
// A list of types, each with a static `name`, chosen by name at run time: the one mechanism
// behind the registries of contact laws and wall rules. The list is a std::tuple of the
// types; nothing of them is constructed to read their names.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

namespace shaker {

template <class List>
struct NamedTypes;

template <class... Types>
struct NamedTypes<std::tuple<Types...>> {
  // "a, b, c": for help texts and messages.
  static std::string names() {
    std::string out;
    ((out += (out.empty() ? "" : ", ") + std::string(Types::name)), ...);
    return out;
  }

  static bool has(std::string_view name) { return ((name == Types::name) || ...); }

  // f(std::type_identity<T>{}) for the type called `name` (f is instantiated for every
  // type of the list); throws std::invalid_argument naming `what` for an unknown name.
  template <class F>
  static auto with(std::string_view name, std::string_view what, F&& f) {
    using First = std::tuple_element_t<0, std::tuple<Types...>>;
    std::optional<std::invoke_result_t<F, std::type_identity<First>>> out;
    ((name == Types::name ? void(out.emplace(f(std::type_identity<Types>{}))) : void()), ...);
    if (!out)
      throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (known: " + names() +
                                  ")");
    return std::move(*out);
  }
};

}  // namespace shaker
