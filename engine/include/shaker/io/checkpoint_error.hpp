#pragma once
// How a checkpoint that cannot be continued is reported: one line, in one exception type,
// whatever failed (the file, its integrity header, HDF5, or a field of the state).
#include <stdexcept>
#include <string>

#include "shaker/io/h5_file.hpp"

namespace shaker {

class CheckpointError : public std::runtime_error {
 public:
  // missing: the file does not exist; damaged: it exists and cannot be trusted (cut short,
  // altered, or holding a state the engines would misread); outdated: an older format.
  enum class Kind { missing, damaged, outdated };

  CheckpointError(Kind kind, const std::string& path, const std::string& detail)
      : std::runtime_error(message(kind, path, detail)), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  static std::string message(Kind kind, const std::string& path, const std::string& detail) {
    switch (kind) {
      case Kind::missing: return "no checkpoint " + path;
      case Kind::outdated: return "outdated checkpoint " + path + ": " + detail;
      default: return "damaged checkpoint " + path + ": " + detail;
    }
  }
  Kind kind_;
};

// The error for a problem found in the object `loc` of an open checkpoint, naming the file
// and the object ("damaged checkpoint run.h5.checkpoint: /engine: x[3] = nan ...").
inline CheckpointError damaged_checkpoint(hid_t loc, const std::string& detail) {
  const std::string object = h5::object_name(loc);
  return {CheckpointError::Kind::damaged, h5::file_name(loc), object.empty() ? detail : object + ": " + detail};
}

// Runs `read`, which reads from the object `loc` of a checkpoint, and reports whatever
// fails in it (HDF5, a length, a range) as a damaged checkpoint. Every load of
// checkpointed state goes through it.
template <class Read>
auto read_checked(hid_t loc, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw damaged_checkpoint(loc, e.what());
  }
}

}  // namespace shaker
