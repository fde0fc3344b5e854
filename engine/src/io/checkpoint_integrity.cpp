#include "shaker/io/checkpoint_integrity.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "shaker/io/checkpoint_error.hpp"

namespace shaker {

namespace {

constexpr std::string_view magic = "shaker checkpoint\n";
// Every HDF5 file without a user block starts with it: a checkpoint of format 1.
constexpr std::string_view hdf5_signature = "\x89HDF\r\n\x1a\n";

std::string header_text(int format, std::uint64_t bytes, std::uint64_t hash) {
  char text[128];
  std::snprintf(text, sizeof text, "%.*sformat %d\nbytes %llu\nxxh64 %016llx\n", int(magic.size()), magic.data(),
                format, static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(hash));
  std::string h(checkpoint_header_bytes, '\0');
  std::memcpy(h.data(), text, std::strlen(text));
  return h;
}

struct Header {
  int format = 0;
  std::uint64_t bytes = 0, hash = 0;
};

// Reads `line` ("<key> <number>\n") at the front of `text`, in `base`; false if it is not
// there.
template <class T>
bool take_field(std::string_view& text, std::string_view key, int base, T& value) {
  if (!text.starts_with(key) || text.size() <= key.size() || text[key.size()] != ' ') return false;
  text.remove_prefix(key.size() + 1);
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  if (ec != std::errc() || end == text.data() || end == text.data() + text.size() || *end != '\n') return false;
  text.remove_prefix(end - text.data() + 1);
  return true;
}

// The header's fields, if the first checkpoint_header_bytes of `file` are exactly the
// header they describe (so that a damaged digit, padding byte or line is noticed).
bool parse_header(std::string_view file, Header& h) {
  std::string_view text = file.substr(magic.size(), checkpoint_header_bytes - magic.size());
  if (!take_field(text, "format", 10, h.format) || !take_field(text, "bytes", 10, h.bytes) ||
      !take_field(text, "xxh64", 16, h.hash))
    return false;
  return file.substr(0, checkpoint_header_bytes) == header_text(h.format, h.bytes, h.hash);
}

// What is wrong with the bytes of a checkpoint file, or nothing.
std::string problem_with(std::string_view file) {
  if (!file.starts_with(magic))
    return file.size() < magic.size() && magic.starts_with(file)
               ? "truncated to " + std::to_string(file.size()) + " bytes, inside its header"
               : "no checkpoint header at the start of the file (not a checkpoint, or its first bytes are damaged)";
  if (file.size() < checkpoint_header_bytes)
    return "truncated to " + std::to_string(file.size()) + " bytes, inside its " +
           std::to_string(checkpoint_header_bytes) + "-byte header";
  Header h;
  if (!parse_header(file, h)) return "its header is damaged";
  if (h.format != checkpoint_format)
    return "format " + std::to_string(h.format) + ", and this shaker reads format " +
           std::to_string(checkpoint_format);
  if (file.size() < h.bytes)
    return "truncated: " + std::to_string(file.size()) + " of its " + std::to_string(h.bytes) + " bytes";
  if (file.size() > h.bytes)
    return std::to_string(file.size()) + " bytes where its header says " + std::to_string(h.bytes) +
           " (something was appended)";
  const std::string_view body = file.substr(checkpoint_header_bytes);
  if (XXH64(body.data(), body.size(), 0) != h.hash)
    return "checksum mismatch: its contents changed after it was written";
  return "";
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

std::string errno_text() { return std::strerror(errno); }

}  // namespace

void seal_checkpoint(const std::string& path) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("sealing checkpoint " + path + ": " + what + ": " + errno_text());
  };
  const Fd fd(::open(path.c_str(), O_RDWR | O_CLOEXEC));
  if (fd.get() < 0) fail("open");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) fail("stat");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size < checkpoint_header_bytes) throw std::logic_error("checkpoint " + path + " has no user block to seal");

  XXH64_state_t* state = XXH64_createState();
  XXH64_reset(state, 0);
  std::vector<char> buffer(1 << 20);
  for (std::uint64_t at = checkpoint_header_bytes; at < size;) {
    const ssize_t n = ::pread(fd.get(), buffer.data(), std::min<std::uint64_t>(buffer.size(), size - at), at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      XXH64_freeState(state);
      fail("read");
    }
    XXH64_update(state, buffer.data(), static_cast<std::size_t>(n));
    at += static_cast<std::uint64_t>(n);
  }
  const std::uint64_t hash = XXH64_digest(state);
  XXH64_freeState(state);

  const std::string header = header_text(checkpoint_format, size, hash);
  for (std::size_t at = 0; at < header.size();) {
    const ssize_t n = ::pwrite(fd.get(), header.data() + at, header.size() - at, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write");
    at += static_cast<std::size_t>(n);
  }
  // On disk before the rename makes it the checkpoint: a power cut then leaves the old
  // checkpoint or this one, never a renamed file whose blocks were not yet written.
  if (::fsync(fd.get()) != 0) fail("sync");
}

std::vector<char> read_sealed_checkpoint(const std::string& path) {
  using Kind = CheckpointError::Kind;
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    if (errno == ENOENT) throw CheckpointError(Kind::missing, path, "");
    throw CheckpointError(Kind::damaged, path, "cannot be opened: " + errno_text());
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw CheckpointError(Kind::damaged, path, "cannot be read: " + errno_text());
  if (!S_ISREG(st.st_mode)) throw CheckpointError(Kind::damaged, path, "not a regular file");

  std::vector<char> bytes(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd.get(), bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw CheckpointError(Kind::damaged, path, "cannot be read: " + errno_text());
    if (n == 0) break;  // shortened while read: the length check below tells
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);

  const std::string_view file(bytes.data(), bytes.size());
  if (file.starts_with(hdf5_signature))
    throw CheckpointError(Kind::outdated, path,
                          "format 1, from before checkpoints had an integrity header; this shaker does not "
                          "resume it (start the run again)");
  if (const std::string problem = problem_with(file); !problem.empty())
    throw CheckpointError(Kind::damaged, path, problem);
  return bytes;
}

}  // namespace shaker
