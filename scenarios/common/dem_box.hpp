#pragma once
// The soft-disk engine of a box scene, built in one place for every scene and shaker-eos:
// the contact law the flags name, calibrated; the numerics; the bottom wall by its rule and
// the elastic top wall. A scene chooses its pair tallies (from its observers) and its body
// force; everything else comes from the flags.
#include <type_traits>
#include <utility>

#include "scene_options.hpp"
#include "shaker/contact/contact_law_registry.hpp"
#include "shaker/dem/dem_engine.hpp"
#include "shaker/walls/wall_rule_registry.hpp"

namespace shaker {

template <AnyContactLaw Law, WallRule BottomRule>
struct DemBox {
  using ContactLawType = Law;
  template <PairNeeds needs, BodyForceField BodyForce = NoBodyForce>
  using Engine = DemEngine<Law, Wall<BottomRule>, Wall<SpecularRule>, BodyForce, needs>;

  ContactSpec contact;
  LawCalibration<Law> calibration;  // throws std::invalid_argument where the law refuses the spec
  DemSettings settings;
  Wall<BottomRule> bottom;
  Wall<SpecularRule> top;

  // `ranks`: the ranks one system is divided over (nullptr: this process steps it all).
  static DemBox from(const SceneOptions& o, RankTransport* ranks = nullptr) {
    DemBox b{.contact = o.contact(), .calibration = {}, .settings = {}, .bottom = {}, .top = {}};
    b.calibration = Law::calibrate(b.contact);
    b.settings = {.box = o.box(),
                  .dt = b.contact.time_step(),
                  .skin = o.skin,
                  .adapt_skin = o.adapt_skin,
                  .contact_reach = b.calibration.law.largest_reach(),
                  .neighbor_method = o.neighbor_method(),
                  .reorder_every = o.reorder_every,
                  .ranks = ranks};
    b.bottom = {.plane = WallPlane::bottom_of(b.settings.box), .rule = BottomRule::from(o.bottom_wall_parameters())};
    b.top = {.plane = WallPlane::top_of(b.settings.box), .rule = {}};
    return b;
  }

  // A fresh engine from `initial`, or one that continues `saved`.
  template <PairNeeds needs, BodyForceField BodyForce = NoBodyForce, class Start>
  Engine<needs, BodyForce> engine(Start&& start, BodyForce body_force = {}) const {
    return Engine<needs, BodyForce>(settings, calibration.law, std::forward<Start>(start), bottom, top, body_force);
  }
};

// f(box) with the DemBox of the contact law and bottom wall rule the flags name (f is
// instantiated for every registered pair), divided over `ranks` where given.
template <class F>
auto with_dem_box(const SceneOptions& o, F&& f, RankTransport* ranks = nullptr) {
  return with_contact_law(o.contact_law, [&](auto law) {
    return with_wall_rule(o.bottom_wall, [&](auto rule) {
      return f(DemBox<typename decltype(law)::type, typename decltype(rule)::type>::from(o, ranks));
    });
  });
}

}  // namespace shaker
