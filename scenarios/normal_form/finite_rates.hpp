#pragma once
// The check both normal-form programs make before work: the shortest wave's linear rates
// must be finite numbers, or the propagators are NaN from the first step.
#include <string>

#include "common/scene_options.hpp"
#include "shaker/continuum/normal_form_parameters.hpp"

namespace shaker {

// Throws std::invalid_argument naming the flag whose size overflows the rates.
inline void require_finite_rates(const continuum::NormalFormParameters& p) {
  const std::string parameter = [&] {
    const char* name = continuum::overflowing_parameter(p);
    return name == nullptr ? std::string() : std::string(name);
  }();
  if (parameter.empty()) return;
  const double k = p.shortest_wavenumber();
  const std::string wave = "the shortest wave, k = " + format_number(k) + " (--length " + format_number(p.length) +
                           " over --points " + std::to_string(p.points) + ")";
  if (parameter == "length") require(false, "--length " + format_number(p.length) + ": " + wave + " whose k^4 overflows");
  if (parameter == "nu")
    require(false, "--nu " + format_number(p.nu) + " gives " + wave + " a damping rate nu k^2 = " +
                       format_number(p.nu * k * k) + " whose square overflows");
  require(false, "--eps " + format_number(p.eps) + " gives " + wave + " a rate k^2 eps = " +
                     format_number(k * k * p.eps) + " that overflows");
}

}  // namespace shaker
