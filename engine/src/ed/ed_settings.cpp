#include "shaker/ed/ed_settings.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "shaker/ed/cell_grid.hpp"

namespace shaker {

namespace {
[[noreturn]] void reject(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

const EdSettings& validated(const EdSettings& s) {
  std::ostringstream m;
  if (!(s.restitution > 0 && s.restitution <= 1)) {
    m << "restitution " << s.restitution << " is outside (0, 1]";
    reject(m.str());
  }
  if (!(s.tc_time >= 0) || !std::isfinite(s.tc_time)) {
    m << "TC time " << s.tc_time << " must be finite and >= 0";
    reject(m.str());
  }
  if (!s.box.periodic_y)
    for (const AnyWallRule* rule : {&s.bottom_rule, &s.top_rule}) std::visit([](const auto& r) { r.check(); }, *rule);
  if (!(s.box.lx > 0 && std::isfinite(s.box.lx)) || !(s.box.ly > 0 && std::isfinite(s.box.ly))) {
    m << "box " << s.box.lx << " x " << s.box.ly << " must have finite positive sides";
    reject(m.str());
  }
  if (!(s.cell_side >= 1 && std::isfinite(s.cell_side))) {
    m << "cell side " << s.cell_side << " must be finite and >= 1 (a disk diameter)";
    reject(m.str());
  }
  if (!std::isfinite(s.gravity.gx) || !std::isfinite(s.gravity.gy)) {
    m << "gravity (" << s.gravity.gx << ", " << s.gravity.gy << ") must be finite";
    reject(m.str());
  }
  if (s.stall_events == 0) reject("stall_events must be positive");
  ed::CellGrid::check_fits(s.box);
  return s;
}

}  // namespace shaker
