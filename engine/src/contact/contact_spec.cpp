#include "shaker/contact/contact_spec.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shaker {

std::string format_significant(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

namespace {
std::string format(double v) { return format_significant(v); }
}  // namespace

void check_common_spec(const ContactSpec& spec) {
  const double q = (1 - spec.restitution) / 2;
  if (!(spec.restitution > 0 && spec.restitution <= 1))
    throw std::invalid_argument("restitution " + format(spec.restitution) + " (--q " + format(q) +
                                ") outside (0, 1]: --q must be in [0, 0.5)");
  if (!(spec.contact_time > 0 && std::isfinite(spec.contact_time)))
    throw std::invalid_argument("contact time " + format(spec.contact_time) + " (--tc) must be positive and finite");
  if (!(spec.steps_per_contact > 0))
    throw std::invalid_argument("steps per contact " + format(spec.steps_per_contact) +
                                " (--steps-per-contact) must be positive");
  if (!(spec.steps_per_contact <= max_steps_per_contact))
    throw std::invalid_argument("--steps-per-contact " + format(spec.steps_per_contact) + " is above " +
                                format(max_steps_per_contact) +
                                ", the most the calibration resolves in well under a second (the phase spread "
                                "is negligible long before); lower --steps-per-contact");
}

}  // namespace shaker
