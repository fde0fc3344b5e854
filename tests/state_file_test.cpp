// A starting state read from a file (init/state_file.hpp): written and read back by id,
// a run's last snapshot found, and every state a run cannot start from refused with the
// disk named.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "shaker/init/initial_state.hpp"
#include "shaker/init/state_file.hpp"
#include "shaker/io/h5_file.hpp"

using namespace shaker;

namespace {

struct ScratchDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("shaker-state-file-" + std::to_string(::getpid()));
  ScratchDir() { std::filesystem::create_directories(path); }
  ~ScratchDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// Three disks in a row along x, far apart.
Particles three_disks() {
  Particles p;
  p.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.x[i] = 2.0 + 3.0 * double(i);
    p.y[i] = 1.5;
    p.vx[i] = 0.25 * double(i);
    p.vy[i] = -0.5;
  }
  return p;
}

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("a state written and read back is the same disks, by id") {
  const ScratchDir dir;
  Particles p = initial_state({.n = 500, .temperature = 1, .seed = 3}, Box{100, 20, false});
  // Stored out of order, as an engine's snapshot is: the read puts disk i at index i.
  p.permute({[&] {
    std::vector<std::uint32_t> order(p.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t((i * 7) % order.size());
    return order;
  }()});
  write_state_file(dir.file("state.h5"), p);
  CHECK(state_file_count(dir.file("state.h5")) == 500);
  const Particles read = read_state_file(dir.file("state.h5"));
  REQUIRE(read.size() == 500);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint32_t id = p.id[k];
    CHECK(read.id[id] == id);
    CHECK(read.x[id] == p.x[k]);
    CHECK(read.y[id] == p.y[k]);
    CHECK(read.vx[id] == p.vx[k]);
    CHECK(read.vy[id] == p.vy[k]);
    CHECK(read.fx[id] == 0);
  }
  Particles checked = read;
  CHECK(starting_state_problem(checked, Box{100, 20, false}, 0).empty());
  CHECK_THROWS_AS(write_state_file(dir.file("state.h5"), p), std::exception);  // never over a file
}

TEST_CASE("a run's file is read from its last snapshot") {
  const ScratchDir dir;
  Particles first = three_disks(), last = three_disks();
  last.x[1] = 9.25;
  {
    h5::File f = h5::File::create(dir.file("run.h5"));
    for (const auto& [name, p] : {std::pair{"/snapshots/000000", &first}, {"/snapshots/000001", &last}}) {
      const h5::Handle g = h5::group(f.id(), name);
      h5::write_array(g.get(), "x", p->x);
      h5::write_array(g.get(), "y", p->y);
      h5::write_array(g.get(), "vx", p->vx);
      h5::write_array(g.get(), "vy", p->vy);
      h5::write_array(g.get(), "id", p->id);
    }
    f.close();
  }
  CHECK(read_state_file(dir.file("run.h5")).x[1] == 9.25);
}

TEST_CASE("a file without a state, or with a broken one, is refused naming the file and the dataset") {
  const ScratchDir dir;
  auto refusal = [](const std::string& path) {
    try {
      read_state_file(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(mentions(refusal(dir.file("missing.h5")), "is not a file"));
  {
    h5::File f = h5::File::create(dir.file("empty.h5"));
    f.close();
  }
  CHECK(mentions(refusal(dir.file("empty.h5")), "holds no state"));
  {
    h5::File f = h5::File::create(dir.file("short.h5"));
    const Particles p = three_disks();
    h5::write_array(f.id(), "x", p.x);
    h5::write_array(f.id(), "y", p.y);
    h5::write_array(f.id(), "vx", std::span<const double>(p.vx).first(2));
    h5::write_array(f.id(), "vy", p.vy);
    f.close();
  }
  CHECK(mentions(refusal(dir.file("short.h5")), "vx"));
  Particles repeated = three_disks();
  repeated.id = {0, 2, 2};
  write_state_file(dir.file("ids.h5"), repeated);
  CHECK(mentions(refusal(dir.file("ids.h5")), "id[2] = 2 repeats id[1]"));
}

TEST_CASE("a state a run cannot start from is refused, the disk named") {
  const Box box{20, 5, false};
  SUBCASE("a value that is not finite") {
    Particles p = three_disks();
    p.vy[2] = std::numeric_limits<double>::quiet_NaN();
    CHECK(mentions(starting_state_problem(p, box, 0), "disk 2: vy = nan is not finite"));
  }
  SUBCASE("a centre through a wall") {
    Particles p = three_disks();
    p.y[1] = 0.4;
    CHECK(mentions(starting_state_problem(p, box, 0), "disk 1 at y = 0.4"));
    p.y[1] = 4.6;
    CHECK(mentions(starting_state_problem(p, box, 0), "is through a wall"));
  }
  SUBCASE("two disks overlapping, across the periodic seam too") {
    Particles p = three_disks();
    p.x[0] = 0.2;
    p.x[2] = 19.5;  // 0.7 apart through x = 0
    CHECK(mentions(starting_state_problem(p, box, 0), "disks 0 and 2 overlap"));
    // Soft disks may start as deep in contact as the law allows, no deeper.
    CHECK(starting_state_problem(p, box, 0.31).empty());
    CHECK(!starting_state_problem(p, box, 0.29).empty());
  }
  SUBCASE("in a box one cell wide and one high, every pair is still compared") {
    const Box narrow{1.5, 1.9, false};
    Particles p;
    p.resize(2);
    p.x = {0.1, 1.2};  // 0.4 apart through the seam
    p.y = {0.9, 1.0};
    p.vx = p.vy = {0, 0};
    CHECK(mentions(starting_state_problem(p, narrow, 0), "disks 0 and 1 overlap"));
  }
  SUBCASE("positions outside the periodic x are wrapped in, not refused") {
    Particles p = three_disks();
    p.x[0] = -0.25;
    CHECK(starting_state_problem(p, box, 0).empty());
    CHECK(p.x[0] == doctest::Approx(19.75));
  }
}
