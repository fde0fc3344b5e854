#pragma once
// Version, git commit, compiler and flags of this build, recorded in every output file.
namespace shaker {
const char* build_version();
const char* build_commit();
const char* build_compiler();
const char* build_flags();
}  // namespace shaker
