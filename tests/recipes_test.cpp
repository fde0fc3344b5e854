// ARCHITECTURE.md's recipes, each followed to a minimal example that must compile and run
// as the recipe says: a contact law, a wall rule and an observer, written here as a
// newcomer would write them, plugged into the engine without touching it.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "shaker/contact/contact_law.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/observe/observer.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/walls/wall_rules.hpp"

using namespace shaker;

namespace {

// A contact law: an undamped Hookean spring, in contact while the disks overlap.
struct HookeanSpring {
  double stiffness = 0;

  using History = NoHistory;
  static constexpr std::string_view name = "hookean";
  static constexpr std::string_view summary = "undamped linear spring (elastic)";
  // Half a period of the reduced mass 1/2 on the spring lasts t_c; elastic, so the
  // restitution asked for must be 1.
  static LawCalibration<HookeanSpring> calibrate(const ContactSpec& spec) {
    const double omega = std::numbers::pi / spec.contact_time;
    return {.law = {0.5 * omega * omega}, .restitution = {1, 1, 1, 1}, .spread_fraction = 0, .warning = {}};
  }
  double largest_reach() const { return 0; }
  ContactForce force(double r, double, NoHistory) const {
    const double f = stiffness * (1 - r);
    return {f, 0};
  }
  double potential_energy(double r, NoHistory) const { return 0.5 * stiffness * (1 - r) * (1 - r); }
  ContactParameters parameters() const { return {{"stiffness", stiffness}}; }
};
static_assert(AnyContactLaw<HookeanSpring>);

// A wall rule: a wall that returns a disk with a fixed fraction of its normal speed.
struct DampedRule {
  static constexpr const char* name = "damped";
  double fraction = 0.5;
  double outgoing_speed(const WallHit& hit) const { return fraction * hit.incoming; }
  static DampedRule from(const WallParameters&) { return {}; }
  void check() const {}
};
static_assert(WallRule<DampedRule>);

// An observer: the number of samples it was shown.
struct SampleCounter {
  static constexpr PairNeeds pair_needs{};
  static constexpr const char* name = "sample_counter";
  static constexpr std::array<const char*, 0> outputs{};
  int samples = 0;
  void sample(const SampleView&, RunOutput&) { ++samples; }
  void summarize(const SampleView&, Summary& summary) const { summary.add("samples", samples); }
  void save(hid_t) const {}
  void load(hid_t, RunOutput&) {}
};
static_assert(Observer<SampleCounter>);
static_assert(pair_needs_of<std::tuple<SampleCounter>>.contacts == false);

DemSettings settings(double dt) { return {.box = {20, 20, true}, .dt = dt, .skin = 0.3}; }

}  // namespace

TEST_CASE("the contact law of the recipe runs in the engine: an elastic collision") {
  const ContactSpec spec{.restitution = 1, .contact_time = 0.05, .steps_per_contact = 200};
  const HookeanSpring law = HookeanSpring::calibrate(spec).law;
  Particles p;
  p.resize(2);
  p.x = {8, 10};
  p.y = {10, 10};
  p.vx = {0.5, -0.5};
  p.vy = {0, 0};
  DemEngine<HookeanSpring, NoWall, NoWall, NoBodyForce, PairNeeds{.contacts = true}> e(settings(spec.time_step()), law, p);
  e.advance_to(3);
  std::vector<double> vx, vy;
  e.synchronized_velocities(vx, vy);
  CHECK(e.ledger().pairs.contacts_begun == 1);
  // Elastic and head-on: the disks leave with their speeds exchanged, to the scheme's O(dt^2).
  CHECK(vx[0] == doctest::Approx(-0.5).epsilon(1e-3));
  CHECK(vx[1] == doctest::Approx(0.5).epsilon(1e-3));
}

TEST_CASE("the wall rule of the recipe runs in the engine: a disk returns at its fraction") {
  const ContactSpec spec{.restitution = 1, .contact_time = 0.05, .steps_per_contact = 20};
  Particles p;
  p.resize(1);
  p.x = {10};
  p.y = {3};
  p.vx = {0};
  p.vy = {-1};
  const DemSettings s{.box = {20, 20, false}, .dt = spec.time_step(), .skin = 0.3};
  const Wall<DampedRule> bottom{.plane = WallPlane::bottom_of(s.box), .rule = {.fraction = 0.5}};
  const Wall<SpecularRule> top{.plane = WallPlane::top_of(s.box), .rule = {}};
  DemEngine<HookeanSpring, Wall<DampedRule>, Wall<SpecularRule>, NoBodyForce, PairNeeds{}> e(
      s, HookeanSpring::calibrate(spec).law, p, bottom, top);
  e.advance_to(4);
  CHECK(e.ledger().bottom_wall_hits == 1);
  CHECK(e.particles().vy[0] == doctest::Approx(0.5));
}
