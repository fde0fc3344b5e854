#pragma once
// Energy given by the walls and lost in contacts, as cumulative series and as mean powers
// over the window; in a steady state the two powers balance. Under gravity the summary
// also has the mean power of gravity, the third term of the books.
#include <array>

#include "shaker/io/run_output.hpp"
#include "shaker/observe/sample_view.hpp"
#include "shaker/observe/window.hpp"
#include "shaker/sim/pair_needs.hpp"

namespace shaker {

class EnergyBalanceObserver {
 public:
  static constexpr PairNeeds pair_needs{.dissipation = true};
  static constexpr const char* name = "energy_balance";
  static constexpr std::array<const char*, 2> outputs{"/timeseries/injected_energy", "/timeseries/dissipated_energy"};

  void sample(const SampleView& s, RunOutput& out) {
    window_.open_if_due(s.ledger, s.in_window);
    out.append("injected_energy", injected(s.ledger));
    out.append("dissipated_energy", s.ledger.pairs.dissipated_energy);
  }

  void save(hid_t g) const { window_.save(g); }
  void load(hid_t g, RunOutput&) { window_.load(g); }

  void summarize(const SampleView& s, Summary& summary) const {
    const double elapsed = window_.elapsed(s.ledger);
    const double in = elapsed > 0 ? (injected(s.ledger) - injected(window_.start())) / elapsed : 0.0;
    const double lost =
        elapsed > 0 ? (s.ledger.pairs.dissipated_energy - window_.start().pairs.dissipated_energy) / elapsed : 0.0;
    summary.add("injected power", in);
    summary.add("dissipated power", lost);
    const double work = s.ledger.body_force_work - window_.start().body_force_work;
    if (work != 0) summary.add("gravity power", elapsed > 0 ? work / elapsed : 0.0);
  }

 private:
  static double injected(const Ledger& l) { return l.bottom_wall_injected + l.top_wall_injected; }
  MeasurementWindow window_;
};

}  // namespace shaker
