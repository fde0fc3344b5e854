#include "shaker/io/run_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

namespace shaker {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& message) { throw std::invalid_argument(message); }

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a fifo";
    case fs::file_type::socket: return "a socket";
    case fs::file_type::symlink: return "a symbolic link";
    default: return "not a regular file";
  }
}

// A path of the run must be absent or a regular file: rename() would replace anything else
// (a device node, a fifo) with the run's file.
bool exists_as_regular_file(const fs::path& p, const std::string& flag_text) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(p, ec);
  if (!fs::exists(s)) return false;
  if (!fs::is_regular_file(s))
    refuse(flag_text + ": " + p.string() + " is " + kind_of(s.type()) + ", and only a regular file can be replaced");
  return true;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

RunFiles RunFiles::claim(const std::string& requested, bool resume, bool overwrite) {
  const std::string flag = "--out " + requested;
  if (requested.empty()) refuse("--out is empty: name the output file");
  if (requested.back() == '/') refuse(flag + " ends in '/': name a file, not a directory");

  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(requested, ec)) && !fs::exists(requested, ec))
    refuse(flag + " is a symbolic link to a missing file");
  const fs::path path = resolve(requested);
  const std::string out = path.string();
  exists_as_regular_file(path, flag);
  // Another run's working files: writing a result over one destroys that run (its
  // .partial or .checkpoint, which --resume needs), live or stopped.
  for (const char* suffix : {".partial", ".checkpoint", ".checkpoint.output", ".lock", ".failed"})
    if (out.ends_with(suffix))
      refuse(flag + " names a run's " + suffix + " file, which a result must not replace: choose another --out");

  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  fs::create_directories(parent, ec);
  if (ec) refuse(flag + ": cannot create the directory " + parent.string() + " (" + ec.message() + ")");
  if (!fs::is_directory(parent)) refuse(flag + ": " + parent.string() + " is not a directory");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    refuse(flag + ": cannot write in " + parent.string() + " (" + errno_text() + ")");
  check_name_length(out, flag);

  // The lock file may be left behind by a killed run; holding its flock is what counts.
  // Another run may unlink it between our open and our flock, so the inode we lock must
  // still be the one at the path.
  const std::string lock_path = out + ".lock";
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    exists_as_regular_file(lock_path, flag);
    fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) refuse(flag + ": cannot create the lock file " + lock_path + " (" + errno_text() + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {};
      const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
      ::close(fd);
      refuse(flag + " is being written by another run" +
             (n > 0 ? std::string(" (pid ") + pid + ")" : std::string()) + ": wait for it, or choose another --out");
    }
    struct stat held {}, at_path {};
    if (::fstat(fd, &held) != 0 || ::stat(lock_path.c_str(), &at_path) != 0 || held.st_ino != at_path.st_ino ||
        held.st_dev != at_path.st_dev) {
      ::close(fd);
      fd = -1;
    }
  }
  if (fd < 0) refuse(flag + ": could not take the lock " + lock_path);
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    refuse(flag + ": cannot write the lock file " + lock_path + " (" + errno_text() + ")");
  RunFiles files(out, fd);

  // With the lock held no other run can change these files under us.
  const bool has_out = exists_as_regular_file(out, flag);
  const bool has_partial = exists_as_regular_file(files.partial(), flag);
  const bool has_checkpoint = exists_as_regular_file(files.checkpoint(), flag);
  const bool has_checkpoint_output = exists_as_regular_file(files.checkpoint_output(), flag);
  if (!resume) {
    if (has_out && !overwrite) refuse("output " + out + " exists (use --overwrite to replace it)");
    if (has_partial && !has_checkpoint && !overwrite)
      refuse(flag + " holds a run that stopped before its first checkpoint (" + files.partial() +
             "): there is nothing to continue; pass --overwrite to start it anew");
    if ((has_partial || has_checkpoint) && !overwrite)
      refuse(flag + " holds a stopped run (" + (has_partial ? files.partial() : files.checkpoint()) +
             "): continue it with --resume, or pass --overwrite to discard it");
    fs::remove(files.partial());
    fs::remove(files.checkpoint());
    fs::remove(files.checkpoint_output());
  } else {
    // The copy kept with the checkpoint is what a resume starts from; .partial only where
    // the checkpoint has none.
    if (!has_partial && !has_checkpoint_output)
      refuse("--resume: no partial output " + files.partial());
    if (!has_checkpoint)
      refuse("--resume: no checkpoint " + files.checkpoint() +
             " (the run stopped before its first checkpoint; start it anew with --overwrite)");
    if (has_out && !overwrite)
      refuse("output " + out + " exists (use --overwrite to replace it when the resumed run completes)");
  }
  return files;
}

void RunFiles::check_name_length(const std::string& out, const std::string& flag_text) {
  const fs::path path(out);
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const long most = ::pathconf(parent.c_str(), _PC_NAME_MAX);
  const std::string longest = path.filename().string() + ".checkpoint.output.tmp";
  if (most > 0 && longest.size() > std::size_t(most))
    refuse(flag_text + ": the run's files would have names of up to " + std::to_string(longest.size()) + " bytes (" +
           longest + "), beyond the " + std::to_string(most) +
           " a file name may have there: choose a shorter name");
}

std::string RunFiles::resolve(const std::string& out) {
  std::error_code ec;
  if (!fs::is_symlink(fs::symlink_status(out, ec))) return out;
  const fs::path target = fs::canonical(out, ec);
  return ec ? out : target.string();
}

RunFiles::RunFiles(RunFiles&& other) noexcept : out_(std::move(other.out_)), lock_fd_(other.lock_fd_) {
  other.lock_fd_ = -1;
}

RunFiles::~RunFiles() {
  if (lock_fd_ < 0) return;
  // Unlink while still holding the lock: a run that opened the old file then fails its
  // inode check and takes a new one.
  ::unlink(lock().c_str());
  ::close(lock_fd_);
}

std::string RunFiles::new_run_id() {
  std::random_device device;
  const std::uint64_t id = (std::uint64_t(device()) << 32) ^ device();
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

}  // namespace shaker
