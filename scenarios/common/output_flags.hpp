#pragma once
// The flags every program that writes a result shares (--out, --overwrite, --resume,
// --quiet), worded for what it writes, and the check of a 64-bit seed.
#include <CLI/CLI.hpp>

#include <string>

namespace shaker {

// `what`: "run", "sweep", "diagram", as the help text names the result.
// Returns --out's option (required unless the caller says otherwise).
CLI::Option* add_output_flags(CLI::App& app, std::string& out, bool& overwrite, bool& resume, bool& quiet,
                              const std::string& what);

// Seeds and counts are unsigned 64-bit: a longer number must not saturate to 2^64 - 1
// unnoticed, nor a sign wrap round (-1 read as 18446744073709551615).
CLI::Validator uint64_validator();

}  // namespace shaker
