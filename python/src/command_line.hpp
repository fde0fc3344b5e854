#pragma once
// A command line for shaker's parsers, made from Python's list of flags.
#include <string>
#include <vector>

namespace shaker::python {

// argv of a command line: its program, then `flags`.
struct CommandLine {
  CommandLine(const std::string& program, const std::vector<std::string>& flags) : args{program} {
    args.insert(args.end(), flags.begin(), flags.end());
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
  }
  CommandLine(const CommandLine&) = delete;  // argv points into args
  int argc() const { return static_cast<int>(args.size()); }
  std::vector<std::string> args;
  std::vector<char*> argv;
};

}  // namespace shaker::python
