#include "state_file.hpp"

#include "shaker/io/h5_file.hpp"

namespace shaker::bench {

void save_state(const Particles& p, const std::filesystem::path& path) {
  const auto tmp = path.string() + ".partial";
  std::filesystem::remove(tmp);
  {
    const h5::File f = h5::File::create(tmp);
    h5::write_array(f.id(), "x", p.x);
    h5::write_array(f.id(), "y", p.y);
    h5::write_array(f.id(), "vx", p.vx);
    h5::write_array(f.id(), "vy", p.vy);
  }
  std::filesystem::rename(tmp, path);
}

Particles load_state(const std::filesystem::path& path) {
  const h5::File f = h5::File::open_read(path.string());
  Particles p;
  p.resize(h5::read_doubles(f.id(), "x").size());
  p.x = h5::read_doubles(f.id(), "x");
  p.y = h5::read_doubles(f.id(), "y");
  p.vx = h5::read_doubles(f.id(), "vx");
  p.vy = h5::read_doubles(f.id(), "vy");
  return p;
}

}  // namespace shaker::bench
