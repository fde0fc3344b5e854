#pragma once
// The shaker-eos command, callable: its executable's main, and the Python module's
// shaker.eos.sweep in process.
#include <functional>
#include <string>

namespace shaker::eos {

// Runs `shaker-eos` with this command line (argv[0] the program) and returns its exit
// status: 0 done, 1 refused or failed, 2 flags that cannot be read, 130 stopped. What is
// wrong goes to `say_error` (one line, without the program's name), or to stderr as
// "shaker-eos: error: ..." when none is given; the report goes to stdout.
int eos_command(int argc, char** argv, const std::function<void(const std::string&)>& say_error = {});

}  // namespace shaker::eos
