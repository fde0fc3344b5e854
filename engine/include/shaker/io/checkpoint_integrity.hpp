#pragma once
// The integrity header of a checkpoint. HDF5 leaves the first 512 bytes of the file (its
// user block) alone; once HDF5 has closed the file they receive a few lines of text: a
// magic line, the format, the file's length in bytes and an xxHash64 of every byte after
// the header. A reader checks them on the raw bytes before HDF5 parses any of it, so that
// a file cut short or altered is refused in one line instead of reaching a library that
// may misread it, print pages of errors or crash.
//
//   shaker checkpoint
//   format 3
//   bytes 1234567
//   xxh64 0123456789abcdef
//   (NUL bytes up to 512)
#include <cstddef>
#include <string>
#include <vector>

namespace shaker {

inline constexpr std::size_t checkpoint_header_bytes = 512;
// 1 was the format before the header (refused as outdated); 2 the one before the
// event-driven engine kept each disk's hits on the top wall (refused as damaged, naming
// both formats: the header is outside the checksum, so an intact format-2 file and a
// damaged format digit cannot be told apart).
inline constexpr int checkpoint_format = 3;

// Writes the header into the user block of the HDF5 file `path` (created with a user block
// of checkpoint_header_bytes and closed) and syncs the file to disk.
void seal_checkpoint(const std::string& path);

// The bytes of the checkpoint at `path`, header included, once the header vouches for
// them; throws CheckpointError (missing, damaged or outdated) otherwise.
std::vector<char> read_sealed_checkpoint(const std::string& path);

}  // namespace shaker
