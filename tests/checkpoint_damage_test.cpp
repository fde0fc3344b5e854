// Checkpoints are not trusted: a file cut short or with any byte changed is refused by its
// checksum, and a file intact but wrong (written through the checkpoint writer, so its
// checksum is valid) by the checks of every field, each with one line naming what is
// wrong, never a crash. Real checkpoints of both engines still load and continue bit for
// bit.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "shaker/ed/cell_grid.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/checkpoint_integrity.hpp"
#include "shaker/io/run_output.hpp"
#include "shaker/observe/pressure.hpp"
#include "shaker/observe/profiles.hpp"
#include "shaker/observe/temperature.hpp"
#include "shaker/util/digest.hpp"
#include "support/small_scenes.hpp"

using namespace shaker;
using namespace shaker::testing;
namespace fs = std::filesystem;

namespace {

const double not_a_number = std::numeric_limits<double>::quiet_NaN();

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("shaker-checkpoint-damage-" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

const TempDir& temp() {
  static const TempDir dir;
  return dir;
}

// What the observers' loads need besides the checkpoint (these three do not use it).
RunOutput& output() {
  static RunOutput out(temp().file("observed.h5"), "observers");
  return out;
}

// A few observers with something accumulated, to save and load.
struct Observers {
  TemperatureObserver temperature;
  PressureObserver pressure;
  ProfileObserver profiles{2.0};

  template <class Engine>
  void sample(const Engine& e) {
    std::vector<double> vx, vy;
    e.synchronized_velocities(vx, vy);
    const SampleView v{e.particles(), vx, vy, e.settings().box, e.ledger(), true};
    temperature.sample(v, output());
    pressure.sample(v, output());
    profiles.sample(v, output());
  }
  void save(hid_t file) const {
    auto one = [&](const auto& ob) {
      h5::Handle g = h5::group(file, std::string("/observers/") + std::decay_t<decltype(ob)>::name);
      ob.save(g.get());
    };
    one(temperature), one(pressure), one(profiles);
  }
  void load(hid_t file) {
    auto one = [&](auto& ob) {
      h5::Handle g = h5::open_group(file, std::string("/observers/") + std::decay_t<decltype(ob)>::name);
      ob.load(g.get(), output());
    };
    one(temperature), one(pressure), one(profiles);
  }
};

using Tamper = std::function<void(hid_t file)>;

template <class State>
void write(const std::string& path, const State& s, const Observers& observers, const Tamper& tamper = {}) {
  write_checkpoint(path, "engine = test\n", {{"/timeseries/time", 12}}, [&](hid_t file) {
    {
      h5::Handle e = h5::group(file, "/engine");
      write_engine_state(e.get(), s);
    }
    observers.save(file);
    if (tamper) tamper(file);
  });
}

// Reads the checkpoint as shaker-box resumes one: its config, its rows, the engine state
// against the settings, the observers. The CheckpointError's message, or "" if it loads;
// any other exception fails the test.
template <class State, class Settings>
std::string load_error(const std::string& path, const Settings& settings, State* loaded = nullptr) {
  try {
    (void)read_checkpoint_config(path);
    const LoadedCheckpoint c = read_checkpoint(path);
    h5::Handle e = h5::open_group(c.file.id(), "/engine");
    State s;
    if constexpr (std::is_same_v<State, DemState>)
      s = read_dem_state(e.get(), settings);
    else
      s = read_ed_state(e.get(), settings);
    Observers observers;
    observers.load(c.file.id());
    if (loaded) *loaded = std::move(s);
    return "";
  } catch (const CheckpointError& e) {
    return e.what();
  }
}

// Refused as damaged, in one line naming the file and `field`.
template <class State, class Settings>
void check_refused(const std::string& path, const Settings& settings, const std::string& field) {
  const std::string message = load_error<State>(path, settings);
  INFO("message: " << message);
  CHECK(message.starts_with("damaged checkpoint " + path + ": "));
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.find(field) != std::string::npos);
}

void replace_doubles(hid_t loc, const std::string& name, const std::vector<double>& v) {
  h5::remove(loc, name);
  h5::write_array(loc, name, v);
}

// The DEM scene: walls, contacts, list rebuilds before the checkpoint.
struct Dem {
  SmallScene scene;
  DemSettings settings;
  ThermalBox engine;
  Observers observers;

  static SmallScene small() {
    SmallScene s;
    s.n = 200;
    s.lx = 20;
    s.ly = 30;
    return s;
  }
  Dem() : scene(small()), settings(scene.settings()), engine(scene.thermal_box()) {
    for (int k = 0; k < 8; ++k) {
      engine.run(60);
      observers.sample(engine);
    }
  }
  ThermalBox resumed(DemState s) const {
    return ThermalBox(settings, scene.law(), std::move(s), thermal_bottom(scene.wall_temperature, scene.seed),
                      elastic_top(scene.ly));
  }
};

const Dem& dem() {
  static const Dem d;
  return d;
}

struct Ed {
  EdSettings settings;
  EdEngine engine;
  Observers observers;

  static EdSettings make() {
    EdSettings s;
    s.box = {20, 40, false};
    s.restitution = 0.9;
    return s;
  }
  Ed() : settings(make()), engine(settings, initial_state({250, 1.0, 3}, settings.box)) {
    for (int k = 1; k <= 8; ++k) {
      engine.advance_to(0.25 * k);
      observers.sample(engine);
    }
  }
};

const Ed& ed_scene() {
  static const Ed d;
  return d;
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
// A new file each time: ext4 flushes a file truncated and rewritten when it is closed.
void put(const std::string& path, const std::vector<char>& bytes) {
  fs::remove(path);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Every truncation and byte flip of the checkpoint at `pristine` is refused as damaged.
template <class State, class Settings>
void check_checksum_catches_damage(const std::string& pristine, const Settings& settings) {
  const std::vector<char> good = bytes_of(pristine);
  REQUIRE(good.size() > 4 * checkpoint_header_bytes);
  const std::string path = pristine + ".damaged";
  auto refused = [&](const std::string& what) {
    const std::string message = load_error<State>(path, settings);
    INFO(what << ": " << message);
    CHECK(message.starts_with("damaged checkpoint " + path + ": "));
    CHECK(message.find('\n') == std::string::npos);
  };

  std::vector<std::size_t> lengths = {0, 1, 7, 17, 18, 40, 100, 511, 512, 513, 600, 1024, 2048, good.size() - 1};
  for (std::size_t k = 1; k < 64; ++k) lengths.push_back(good.size() * k / 64);
  for (const std::size_t n : lengths) {
    put(path, std::vector<char>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)));
    refused("truncated to " + std::to_string(n) + " bytes");
  }
  std::vector<char> longer = good;
  longer.push_back('\0');
  put(path, longer);
  refused("one byte appended");

  std::vector<std::size_t> offsets;
  for (std::size_t at = 0; at < 128; ++at) offsets.push_back(at);  // the header's text and after
  for (const std::size_t at : {200, 300, 511}) offsets.push_back(at);
  for (std::size_t k = 0; k < 400; ++k) offsets.push_back(512 + (good.size() - 512) * k / 400);
  offsets.push_back(good.size() - 1);
  for (const std::size_t at : offsets)
    for (const unsigned char mask : {0x01, 0x80, 0xFF}) {
      std::vector<char> flipped = good;
      flipped[at] = static_cast<char>(flipped[at] ^ mask);
      put(path, flipped);
      refused("byte " + std::to_string(at) + " xor " + std::to_string(mask));
    }
}

// The list's first pair, mislisted: with `both`, gone from both rows; else in one row
// where it must be in another (a pair of one tile in its upper disk's row instead of its
// lower's, or a pair across tiles in one of its two rows). The entries' values go along.
// One list entry of a rewritten list: its row, its partner and the entry of the old list
// whose values (contact flag, the law's columns) it takes.
struct Entry {
  std::uint32_t row, partner, from;
};

// s's list replaced by `entries` (sorted here), the entries' values with them.
void relist(DemState& s, std::vector<Entry> entries) {
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.row != b.row ? a.row < b.row : a.partner < b.partner; });
  const NeighborList& l = s.list;
  NeighborList out;
  out.cutoff = l.cutoff;
  out.offsets.assign(l.offsets.size(), 0);
  std::vector<std::uint8_t> flags;
  auto history = s.contact_history;
  for (auto& [name, column] : history) column.clear();
  for (const Entry& e : entries) {
    ++out.offsets[e.row + 1];
    out.neighbors.push_back(e.partner);
    if (!s.contact_flags.empty()) flags.push_back(s.contact_flags[e.from]);
    for (std::size_t c = 0; c < history.size(); ++c) history[c].second.push_back(s.contact_history[c].second[e.from]);
  }
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  s.list = out;
  s.contact_flags = flags;
  s.contact_history = history;
}

void mislist_pair(DemState& s, bool both) {
  const NeighborList& l = s.list;
  std::vector<Entry> entries;
  for (std::uint32_t r = 0; r + 1 < l.offsets.size(); ++r)
    for (std::uint32_t m = l.offsets[r]; m < l.offsets[r + 1]; ++m) entries.push_back({r, l.neighbors[m], m});
  REQUIRE(!entries.empty());
  const std::uint32_t i = std::min(entries[0].row, entries[0].partner), j = std::max(entries[0].row, entries[0].partner);
  const std::uint32_t moved_from = entries[0].from;
  std::erase_if(entries, [&](const Entry& e) {
    const bool of_pair = std::min(e.row, e.partner) == i && std::max(e.row, e.partner) == j;
    return of_pair && (both || e.row == i);
  });
  const bool listed_in_j = std::any_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.row == j && e.partner == i; });
  if (!both && !listed_in_j) entries.push_back({j, i, moved_from});
  relist(s, entries);
}

// The state with every pair of one tile in both rows, its entries' state copied to the
// second entry: the list as a format 1 checkpoint held it.
DemState with_pairs_in_both_rows(DemState s) {
  const NeighborList& l = s.list;
  std::vector<Entry> entries;
  for (std::uint32_t i = 0; i + 1 < l.offsets.size(); ++i)
    for (std::uint32_t m = l.offsets[i]; m < l.offsets[i + 1]; ++m) {
      const std::uint32_t j = l.neighbors[m];
      entries.push_back({i, j, m});
      if (j > i && in_one_tile(i, j, TileSweep::disks_per_tile)) entries.push_back({j, i, m});
    }
  const std::size_t before = l.neighbors.size();
  relist(s, entries);
  REQUIRE(s.list.neighbors.size() > before);
  return s;
}

}  // namespace

TEST_CASE("checkpoints of both engines load and continue bit for bit") {
  SUBCASE("DEM between walls, at many points of a run") {
    const Dem& d = dem();
    ThermalBox straight = d.resumed(d.engine.state());
    for (int k = 0; k < 12; ++k) {
      straight.run(37);
      const std::string path = temp().file("dem-ok.checkpoint");
      write(path, straight.state(), d.observers);
      DemState s;
      REQUIRE(load_error<DemState>(path, d.settings, &s) == "");
      ThermalBox resumed = d.resumed(std::move(s));
      ThermalBox reference = d.resumed(straight.state());
      resumed.run(50);
      reference.run(50);
      CHECK(state_digest(resumed.particles(), d.settings.box, resumed.steps()) ==
            state_digest(reference.particles(), d.settings.box, reference.steps()));
    }
  }
  SUBCASE("DEM with hard-disk matching: the contacts' reaches are saved") {
    SmallScene scene = Dem::small();
    scene.contact_time = 0.08;  // reaches of a few percent of a diameter
    scene.matched_up_to_speed = 4;
    const DemSettings settings = scene.settings();
    using MatchedBox = ThermalBoxOf<MatchedSpringDashpot>;
    auto make = [&](DemState state) {
      return MatchedBox(settings, scene.matched_law(), std::move(state),
                        thermal_bottom(scene.wall_temperature, scene.seed), elastic_top(scene.ly));
    };
    MatchedBox straight = scene.thermal_box_of(scene.matched_law());
    std::size_t in_contact = 0;
    auto column = [](const DemState& s, const std::string& name) -> const std::vector<double>& {
      for (const auto& [field, values] : s.contact_history)
        if (field == name) return values;
      FAIL("no column " << name);
      throw;
    };
    for (int k = 0; k < 12; ++k) {
      straight.run(23);
      const DemState saved = straight.state();
      const std::vector<double>& reach = column(saved, "contact_reach");
      REQUIRE(reach.size() == saved.list.neighbors.size());
      REQUIRE(column(saved, "contact_damping_scale").size() == saved.list.neighbors.size());
      in_contact += std::count_if(reach.begin(), reach.end(), [](double r) { return r > 0; });
      const std::string path = temp().file("dem-matched.checkpoint");
      write(path, saved, Observers{});
      DemState s;
      REQUIRE(load_error<DemState>(path, settings, &s) == "");
      MatchedBox resumed = make(std::move(s)), reference = make(straight.state());
      resumed.run(50);
      reference.run(50);
      CHECK(state_digest(resumed.particles(), settings.box, resumed.steps()) ==
            state_digest(reference.particles(), settings.box, reference.steps()));
    }
    CHECK(in_contact > 0);  // the checkpoints caught contacts with their reach
    // As a format 1 checkpoint held it (io/checkpoint_formats.hpp): every pair in both rows,
    // the columns named by no attribute, no state format. It is brought to the engine's
    // form when read, and continues bit for bit.
    {
      DemState old = with_pairs_in_both_rows(straight.state());
      const std::string path = temp().file("dem-format-1.checkpoint");
      write(path, old, Observers{}, [](hid_t file) {
        h5::Handle e = h5::open_group(file, "/engine");
        H5Adelete(e.get(), "state_format");
        H5Adelete(e.get(), "contact_history");
      });
      DemState s;
      REQUIRE(load_error<DemState>(path, settings, &s) == "");
      CHECK(s.list.neighbors.size() == straight.state().list.neighbors.size());
      MatchedBox resumed = make(std::move(s)), reference = make(straight.state());
      resumed.run(50);
      reference.run(50);
      CHECK(state_digest(resumed.particles(), settings.box, resumed.steps()) ==
            state_digest(reference.particles(), settings.box, reference.steps()));
      // The engine itself takes its own form only.
      CHECK_THROWS_WITH_AS(make(with_pairs_in_both_rows(straight.state())), doctest::Contains("in both rows"),
                           std::invalid_argument);
    }
    // A state without reaches (saved with the plain law) is refused, not run with every
    // contact forgotten.
    DemState plain = straight.state();
    plain.contact_history.clear();
    CHECK_THROWS_WITH_AS(make(plain), doctest::Contains("lacks contact_reach"), std::invalid_argument);
    // And a linear law's engine refuses a matched state, rather than forget its contacts.
    CHECK_THROWS_WITH_AS(ThermalBox(settings, scene.law(), straight.state(),
                                    thermal_bottom(scene.wall_temperature, scene.seed), elastic_top(scene.ly)),
                         doctest::Contains("has contact_reach, which the contact law linear does not keep"),
                         std::invalid_argument);
    // Values the matched law would never have written, named with the entry.
    auto refused = [&](const std::string& name, std::size_t m, double value, const std::string& why) {
      DemState bad = straight.state();
      for (auto& [field, values] : bad.contact_history)
        if (field == name) values[m] = value;
      CAPTURE(name);
      CHECK_THROWS_WITH_AS(make(bad), doctest::Contains(why.c_str()), std::invalid_argument);
    };
    refused("contact_reach", 2, -0.5, "contact_reach[2] = -0.5 is neither -1 (no contact) nor a finite reach >= 0");
    refused("contact_reach", 1, not_a_number, "contact_reach[1] = nan is neither");
    refused("contact_reach", 0, 1 + settings.contact_reach, "contact_reach[0] = ");
    refused("contact_reach", 0, 1 + settings.contact_reach, "is beyond the largest reach");
    refused("contact_damping_scale", 0, 2, "contact_damping_scale[0] = 2 is outside [0, 1]");
  }
  SUBCASE("DEM with an adapted skin: a resumed run takes the skins the straight one takes") {
    SmallScene scene = Dem::small();
    scene.adapt_skin = true;
    scene.skin = 0.8;  // far from where it settles: the skin changes at the builds
    const DemSettings settings = scene.settings();
    auto make = [&](DemState state) {
      return ThermalBox(settings, scene.law(), std::move(state), thermal_bottom(scene.wall_temperature, scene.seed),
                        elastic_top(scene.ly));
    };
    ThermalBox straight = scene.thermal_box();
    for (int k = 0; k < 8; ++k) {
      straight.run(41);
      const std::string path = temp().file("dem-adapted.checkpoint");
      write(path, straight.state(), Observers{});
      DemState s;
      REQUIRE(load_error<DemState>(path, settings, &s) == "");
      ThermalBox resumed = make(std::move(s));
      CHECK(resumed.settings().skin == straight.settings().skin);
      resumed.run(60);
      straight.run(60);
      CHECK(resumed.settings().skin == straight.settings().skin);
      CHECK(state_digest(resumed.particles(), settings.box, resumed.steps()) ==
            state_digest(straight.particles(), settings.box, straight.steps()));
    }
    CHECK(straight.settings().skin != scene.skin);
  }
  SUBCASE("DEM periodic, k-d tree list") {
    SmallScene scene = Dem::small();
    scene.neighbor = NeighborMethod::kd_tree;
    PeriodicBox e = scene.periodic_box();
    for (int k = 0; k < 6; ++k) {
      e.run(97);
      const std::string path = temp().file("dem-periodic.checkpoint");
      write(path, e.state(), Observers{});
      CHECK(load_error<DemState>(path, scene.settings(true)) == "");
    }
  }
  SUBCASE("event-driven, with walls and periodic") {
    for (const bool periodic : {false, true}) {
      EdSettings settings = Ed::make();
      settings.box.periodic_y = periodic;
      EdEngine e(settings, initial_state({250, 1.0, 5}, settings.box));
      for (int k = 1; k <= 6; ++k) {
        e.advance_to(0.3 * k);
        const std::string path = temp().file("ed-ok.checkpoint");
        write(path, e.state(), Observers{});
        EdState s;
        REQUIRE(load_error<EdState>(path, settings, &s) == "");
        EdEngine resumed(settings, std::move(s)), reference(settings, e.state());
        resumed.advance_to(e.time() + 1);
        reference.advance_to(e.time() + 1);
        CHECK(state_digest(resumed.particles(), settings.box, 0) ==
              state_digest(reference.particles(), settings.box, 0));
      }
    }
  }
}

TEST_CASE("a missing checkpoint is told apart from a damaged or outdated one") {
  const std::string missing = temp().file("none.checkpoint");
  try {
    (void)read_checkpoint_config(missing);
    FAIL("a missing file was read");
  } catch (const CheckpointError& e) {
    CHECK(e.kind() == CheckpointError::Kind::missing);
    CHECK(std::string(e.what()) == "no checkpoint " + missing);
  }

  // Format 1: the same HDF5 file, without the integrity header.
  const std::string old = temp().file("old.checkpoint");
  fs::remove(old);
  {
    h5::File f = h5::File::create(old);
    h5::Handle root = h5::group(f.id(), "/");
    h5::set_attribute(root.get(), "config", std::string("engine = dem\n"));
  }
  try {
    (void)read_checkpoint(old);
    FAIL("an outdated checkpoint was read");
  } catch (const CheckpointError& e) {
    CHECK(e.kind() == CheckpointError::Kind::outdated);
    CHECK(std::string(e.what()).starts_with("outdated checkpoint " + old + ": format 1"));
  }

  const std::string dir = temp().file("a-directory.checkpoint");
  fs::create_directories(dir);
  CHECK(load_error<DemState>(dir, dem().settings).starts_with("damaged checkpoint " + dir + ": "));
}

TEST_CASE("a failed write keeps the previous checkpoint") {
  const Dem& d = dem();
  const std::string path = temp().file("kept.checkpoint");
  write(path, d.engine.state(), d.observers);
  CHECK_THROWS_AS(write_checkpoint(path, "engine = test\n", {},
                                   [&](hid_t) { throw std::runtime_error("disk full"); }),
                  std::runtime_error);
  DemState s;
  REQUIRE(load_error<DemState>(path, d.settings, &s) == "");
  CHECK(s.ledger.steps == d.engine.steps());
}

TEST_CASE("every truncation and flipped byte is caught by the checksum") {
  SUBCASE("DEM") {
    const std::string path = temp().file("dem-pristine.checkpoint");
    write(path, dem().engine.state(), dem().observers);
    check_checksum_catches_damage<DemState>(path, dem().settings);
  }
  SUBCASE("event-driven") {
    const std::string path = temp().file("ed-pristine.checkpoint");
    write(path, ed_scene().engine.state(), ed_scene().observers);
    check_checksum_catches_damage<EdState>(path, ed_scene().settings);
  }
}

TEST_CASE("an intact DEM checkpoint holding a bad state is refused, naming the field") {
  const Dem& d = dem();
  const std::string path = temp().file("dem-crafted.checkpoint");
  const std::size_t n = d.engine.particles().size();
  auto state_case = [&](const std::string& field, const std::function<void(DemState&)>& change) {
    INFO("field " << field);
    DemState s = d.engine.state();
    change(s);
    write(path, s, d.observers);
    check_refused<DemState>(path, d.settings, field);
  };
  auto file_case = [&](const std::string& field, const Tamper& tamper) {
    INFO("field " << field);
    write(path, d.engine.state(), d.observers, tamper);
    check_refused<DemState>(path, d.settings, field);
  };
  auto engine_group = [](hid_t file) { return h5::open_group(file, "/engine"); };

  REQUIRE(d.engine.neighbor_list().neighbors.size() > 4);
  REQUIRE(d.engine.ledger().neighbor_builds > 1);

  state_case("dataset vx has 199 values, expected 200", [](DemState& s) { s.particles.vx.pop_back(); });
  state_case("dataset x_ref has", [](DemState& s) { s.x_ref.push_back(1); });
  state_case("dataset list_offsets has", [](DemState& s) { s.list.offsets.pop_back(); });
  state_case("vx[3] = nan is not finite", [](DemState& s) { s.particles.vx[3] = not_a_number; });
  state_case("fy[0] = inf", [](DemState& s) { s.particles.fy[0] = INFINITY; });
  state_case("id[1]", [](DemState& s) { s.particles.id[1] = s.particles.id[0]; });
  state_case("id[0] = 200 is not below", [n](DemState& s) { s.particles.id[0] = static_cast<std::uint32_t>(n); });
  state_case("list_neighbors[", [n](DemState& s) { s.list.neighbors[2] = static_cast<std::uint32_t>(n + 5); });
  state_case("its own neighbor", [](DemState& s) {
    std::uint32_t i = 0;
    while (s.list.offsets[i + 1] == s.list.offsets[i]) ++i;
    s.list.neighbors[s.list.offsets[i]] = i;
  });
  state_case("list_offsets[", [](DemState& s) {
    std::size_t i = 1;
    while (s.list.offsets[i] == s.list.offsets[i + 1]) ++i;
    std::swap(s.list.offsets[i], s.list.offsets[i + 1]);
  });
  state_case("list_offsets[0]", [](DemState& s) { s.list.offsets[0] = 1; });
  state_case("but list_neighbors has", [](DemState& s) { s.list.neighbors.push_back(0); });
  state_case("does not list disk", [](DemState& s) { mislist_pair(s, false); });
  state_case("of the neighbor list", [](DemState& s) { mislist_pair(s, true); });
  state_case("contact_flags has", [](DemState& s) { s.contact_flags.pop_back(); });
  state_case("contact_flags[", [](DemState& s) { s.contact_flags[1] = 2; });
  // A contact law's columns hold one value per entry (their values are the law's to judge:
  // the matched case of "checkpoints of both engines load and continue bit for bit").
  state_case("contact_reach has", [](DemState& s) {
    s.contact_history = {{"contact_reach", std::vector<double>(s.list.neighbors.size() + 1, -1.0)}};
  });
  state_case("contact_damping_scale has", [](DemState& s) {
    s.contact_history = {{"contact_damping_scale", std::vector<double>(3, 1.0)}};
  });
  state_case("list_cutoff", [](DemState& s) { s.list.cutoff = not_a_number; });
  state_case("list_cutoff = 1.25", [](DemState& s) { s.list.cutoff = 1.25; });
  state_case("displacement_bound = -1", [](DemState& s) { s.displacement_bound = -1; });
  state_case("exceeds half the skin", [](DemState& s) { s.displacement_bound = 0.2; });
  state_case("is after the ledger's step", [](DemState& s) { s.last_build_step = s.ledger.steps + 5; });
  state_case("do not nest within the list's", [](DemState& s) { s.entries_within_base = s.list.neighbors.size() + 1; });
  state_case("beyond displacement_bound", [](DemState& s) { s.particles.x[4] += 0.5; });
  state_case("x_ref[0]", [&](DemState& s) {
    s.x_ref[0] += d.scene.lx;
    s.particles.x[0] += d.scene.lx;
  });
  state_case("y_ref[0]", [](DemState& s) {
    s.particles.y[0] += -0.6 - s.y_ref[0];
    s.y_ref[0] = -0.6;
  });
  state_case("is not steps * dt", [&](DemState& s) { s.ledger.time += 0.5 * d.settings.dt; });
  state_case("ledger time", [](DemState& s) { s.ledger.time = -1; });
  state_case("ledger dissipated_energy = nan", [](DemState& s) { s.ledger.pairs.dissipated_energy = not_a_number; });

  file_case("/engine/ledger: attribute steps = -1 is negative", [&](hid_t f) {
    h5::Handle l = h5::open_group(f, "/engine/ledger");
    h5::set_attribute(l.get(), "steps", std::int64_t{-1});
  });
  file_case("attribute top_wall_hits = -7", [&](hid_t f) {
    h5::Handle l = h5::open_group(f, "/engine/ledger");
    h5::set_attribute(l.get(), "top_wall_hits", std::int64_t{-7});
  });
  file_case("attribute first_step = 7", [&](hid_t f) {
    h5::set_attribute(engine_group(f).get(), "first_step", std::int64_t{7});
  });
  file_case("dataset x does not hold floating-point numbers", [&](hid_t f) {
    h5::Handle e = engine_group(f);
    h5::remove(e.get(), "x");
    h5::write_array(e.get(), "x", std::vector<std::uint32_t>(n, 1));
  });
  file_case("open dataset y_ref", [&](hid_t f) { h5::remove(engine_group(f).get(), "y_ref"); });
  file_case("group ledger is missing", [&](hid_t f) { h5::remove(engine_group(f).get(), "ledger"); });
  file_case("dataset list_neighbors claims 1000000000000 values", [&](hid_t f) {
    // An extent with no data behind it (never written): HDF5 would read fill values.
    h5::Handle e = engine_group(f);
    h5::remove(e.get(), "list_neighbors");
    const hsize_t dims[1] = {1000000000000ull}, chunk[1] = {1024};
    h5::Handle space(H5Screate_simple(1, dims, nullptr));
    h5::Handle props(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(props.get(), 1, chunk);
    h5::Handle set(H5Dcreate2(e.get(), "list_neighbors", H5T_STD_U32LE, space.get(), H5P_DEFAULT, props.get(),
                              H5P_DEFAULT));
  });
  file_case("attribute displacement_bound does not hold exactly one value", [&](hid_t f) {
    // Read into one double, two values would overflow it.
    h5::Handle e = engine_group(f);
    H5Adelete(e.get(), "displacement_bound");
    const hsize_t dims[1] = {2};
    const double values[2] = {0, 0};
    h5::Handle space(H5Screate_simple(1, dims, nullptr));
    h5::Handle a(H5Acreate2(e.get(), "displacement_bound", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(a.get(), H5T_NATIVE_DOUBLE, values);
  });
  file_case("attribute config is not a fixed-length string", [&](hid_t f) {
    h5::Handle root = h5::open_group(f, "/");
    H5Adelete(root.get(), "config");
    h5::Handle type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type.get(), H5T_VARIABLE);
    h5::Handle space(H5Screate(H5S_SCALAR));
    h5::Handle a(H5Acreate2(root.get(), "config", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    const char* text = "engine = dem\n";
    H5Awrite(a.get(), type.get(), &text);
  });
  file_case("open attribute config", [&](hid_t f) { H5Adelete(h5::open_group(f, "/").get(), "config"); });
  file_case("/output_rows: attribute |timeseries|time = -3 is negative", [&](hid_t f) {
    h5::set_attribute(h5::open_group(f, "/output_rows").get(), "|timeseries|time", std::int64_t{-3});
  });
  file_case("/observers/temperature: dataset sums has 2 values, expected 3", [&](hid_t f) {
    replace_doubles(h5::open_group(f, "/observers/temperature").get(), "sums", {1, 2});
  });
  file_case("/observers/temperature: sums holds nan", [&](hid_t f) {
    replace_doubles(h5::open_group(f, "/observers/temperature").get(), "sums", {1, not_a_number, 2});
  });
  file_case("/observers/pressure: attribute samples = -4 is negative", [&](hid_t f) {
    h5::set_attribute(h5::open_group(f, "/observers/pressure").get(), "samples", std::int64_t{-4});
  });
  file_case("/observers/pressure/window: attribute contacts_begun = -2", [&](hid_t f) {
    h5::Handle w = h5::group(f, "/observers/pressure/window");
    write_ledger(w.get(), d.engine.ledger());
    h5::set_attribute(w.get(), "contacts_begun", std::int64_t{-2});
  });
  file_case("/observers/profiles: dataset vx2 has", [&](hid_t f) {
    replace_doubles(h5::open_group(f, "/observers/profiles").get(), "vx2", {1, 2});
  });
  file_case("/observers/profiles: count holds -1", [&](hid_t f) {
    h5::Handle g = h5::open_group(f, "/observers/profiles");
    std::vector<double> count = h5::read_doubles(g.get(), "count");
    count[0] = -1;
    replace_doubles(g.get(), "count", count);
  });

  SUBCASE("no engine state") {
    write_checkpoint(path, "engine = test\n", {}, [](hid_t) {});
    check_refused<DemState>(path, d.settings, "group /engine is missing");
  }
}

TEST_CASE("an intact event-driven checkpoint holding a bad state is refused, naming the field") {
  const Ed& d = ed_scene();
  const std::string path = temp().file("ed-crafted.checkpoint");
  const std::uint32_t n = static_cast<std::uint32_t>(d.engine.particles().size());
  auto state_case = [&](const std::string& field, const std::function<void(EdState&)>& change) {
    INFO("field " << field);
    EdState s = d.engine.state();
    change(s);
    write(path, s, d.observers);
    check_refused<EdState>(path, d.settings, field);
  };
  auto file_case = [&](const std::string& field, const Tamper& tamper) {
    INFO("field " << field);
    write(path, d.engine.state(), d.observers, tamper);
    check_refused<EdState>(path, d.settings, field);
  };
  // A pair event.
  auto pair_event = [](EdState& s) -> ed::Event& {
    return *std::find_if(s.queue.begin(), s.queue.end(), [](const ed::Event& e) { return e.is_pair(); });
  };
  {
    EdState s = d.engine.state();
    REQUIRE(std::any_of(s.queue.begin(), s.queue.end(), [](const ed::Event& e) { return e.is_pair(); }));
    REQUIRE(std::isfinite(s.exit_time[0]));
  }

  state_case("dataset vy has", [](EdState& s) { s.vy.pop_back(); });
  state_case("dataset cell has", [](EdState& s) { s.cell.push_back(0); });
  state_case("vx[5] = nan", [](EdState& s) { s.vx[5] = not_a_number; });
  state_case("exit_time[2] = nan", [](EdState& s) { s.exit_time[2] = not_a_number; });
  state_case("id[3]", [](EdState& s) { s.id[3] = s.id[4]; });
  state_case("t[0]", [](EdState& s) { s.t[0] = s.ledger.time + 1; });
  state_case("last_collision[1]", [](EdState& s) { s.last_collision[1] = s.ledger.time + 1; });
  state_case("event_i 250 is not below the 250 disks", [n](EdState& s) { s.queue[0].i = n; });
  state_case("event_partner 253", [&](EdState& s) { pair_event(s).partner = n + 3; });
  state_case("event_partner", [&](EdState& s) { pair_event(s).partner = pair_event(s).i; });
  state_case("event_time nan", [](EdState& s) { s.queue[1].time = not_a_number; });
  state_case("event_time", [](EdState& s) { s.queue[1].time = s.ledger.time - 1; });
  state_case("has no pending event", [](EdState& s) { std::erase_if(s.queue, [](const ed::Event& e) { return e.i == 0; }); });
  state_case("has no pending event", [](EdState& s) { ++s.queue[0].stamp_i; });
  state_case("counts: ", [](EdState& s) { ++s.counts.events; });
  state_case("collisions made elastic", [](EdState& s) { s.counts.made_elastic = s.ledger.pairs.contacts_begun + 1; });
  state_case("events at the stall mark", [](EdState& s) { s.events_at_mark = s.counts.events + 1; });
  state_case("stall_mark", [](EdState& s) { s.stall_mark = not_a_number; });
  state_case("bottom_hits add up", [](EdState& s) { ++s.bottom_hits[0]; });
  state_case("neighbor builds", [](EdState& s) { s.ledger.steps = 3; });
  state_case("cell[0]", [](EdState& s) { s.cell[0] = 5000; });
  state_case("outside its cell", [](EdState& s) { s.x[0] = s.x[0] < 10 ? s.x[0] + 3 : s.x[0] - 3; });
  state_case("puts the disk through a wall", [&](EdState& s) {
    // Into the bottom row of cells, which ends at the wall: inside its cell, through the wall.
    const ed::CellGrid grid(d.settings.box, d.settings.cell_side);
    s.y[0] = 0.2;
    s.cell[0] = s.cell[0] % static_cast<std::uint32_t>(grid.nx());
  });
  state_case("disks 0 and 1 overlap", [](EdState& s) {
    s.x[1] = s.x[0], s.y[1] = s.y[0], s.vx[1] = s.vx[0], s.vy[1] = s.vy[0], s.t[1] = s.t[0];
    s.cell[1] = s.cell[0];
  });

  file_case("dataset counts has 7 values, expected 8", [](hid_t f) {
    h5::Handle e = h5::open_group(f, "/engine");
    h5::remove(e.get(), "counts");
    h5::write_array(e.get(), "counts", std::vector<std::uint64_t>(7, 0));
  });
  file_case("dataset event_partner has", [](hid_t f) {
    h5::Handle e = h5::open_group(f, "/engine");
    std::vector<std::uint32_t> partner = h5::read_uint32s(e.get(), "event_partner");
    partner.pop_back();
    h5::remove(e.get(), "event_partner");
    h5::write_array(e.get(), "event_partner", partner);
  });
  file_case("attribute contacts_begun = -1 is negative", [](hid_t f) {
    h5::set_attribute(h5::open_group(f, "/engine/ledger").get(), "contacts_begun", std::int64_t{-1});
  });
}
