#include "state_file.hpp"

#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"

namespace shaker::bench {

void save_state(const Particles& p, const std::filesystem::path& path) {
  const auto tmp = path.string() + ".partial";
  std::filesystem::remove(tmp);
  {
    const h5::File f = h5::File::create(tmp);
    write_particles(f.id(), p);
  }
  std::filesystem::rename(tmp, path);
}

Particles load_state(const std::filesystem::path& path) {
  const h5::File f = h5::File::open_read(path.string());
  return read_particles(f.id());
}

}  // namespace shaker::bench
