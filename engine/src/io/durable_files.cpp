#include "shaker/io/durable_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace shaker {

void sync_directory_of(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void copy_durably(const std::string& from, const std::string& to) {
  const std::string tmp = to + ".tmp";
  auto failed = [&](const std::string& reason) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("copying " + from + " to " + to + " failed: " + reason);
  };
  std::error_code ec;
  std::filesystem::copy_file(from, tmp, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) failed(ec.message());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) failed(std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int sync_error = errno;
  ::close(fd);
  if (!synced) failed(std::strerror(sync_error));
  std::filesystem::rename(tmp, to, ec);
  if (ec) failed(ec.message());
  sync_directory_of(to);
}

}  // namespace shaker
