#pragma once
// Files replaced so that a kill or a power cut leaves at the name either the old file or
// the new one, whole: the new one is written beside it, synced, renamed over it, and the
// directory synced.
#include <string>

namespace shaker {

// Copies `from` to `to` that way (through `to`.tmp). Throws std::runtime_error naming
// both files and the system's reason; `to` is then as it was.
void copy_durably(const std::string& from, const std::string& to);

// The rename on disk too: after a power cut the directory names the new file or the old
// one. Best effort: not every file system syncs directories.
void sync_directory_of(const std::string& path);

}  // namespace shaker
