#pragma once
// The flags every program that writes a result shares (--out, --overwrite, --resume,
// --quiet), worded for what it writes, and the checks of a 64-bit seed and of a --config
// file.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace shaker {

// `what`: "run", "sweep", "diagram", as the help text names the result.
// Returns --out's option (required unless the caller says otherwise).
CLI::Option* add_output_flags(CLI::App& app, std::string& out, bool& overwrite, bool& resume, bool& quiet,
                              const std::string& what);

// --check: every flag, file and setting checked as for the work, then exit 0 with one
// `<program>: checked: ...` line on stdout instead of working; --out is not claimed (no
// file or directory is made). What a user runs before a week-long job, and what the
// binaries' fuzzer (tests/binaries_fuzz_test.sh) drives.
CLI::Option* add_check_flag(CLI::App& app, bool& check);
// The line --check prints.
void print_checked(const std::string& program, const std::string& what);

// Where a command callable in process (shaker-eos, shaker-normal-form) says what is wrong:
// to `say_error` when its caller takes the line itself (the Python module), else to stderr
// as "<program>: error: <line>".
std::function<void(const std::string&)> refusal_sink(const std::string& program,
                                                     const std::function<void(const std::string&)>& say_error);

// Seeds and counts are unsigned 64-bit: a longer number must not saturate to 2^64 - 1
// unnoticed, nor a sign wrap round (-1 read as 18446744073709551615).
CLI::Validator uint64_validator();

// A --config file is a few lines of text: a binary file would otherwise parse into
// whatever keys its bytes happen to spell, and a device or an endless stream would be read
// for ever. Refused, naming the file: a control byte (with its line), more than 1 MiB, a
// UTF-8 byte-order mark (CLI11 would read it as part of the first key).
CLI::Validator config_file_validator();

}  // namespace shaker
