#pragma once
// The shaker-normal-form command, callable: its executable's main, and the Python module's
// shaker.normal_form.solve in process.
#include <functional>
#include <string>

namespace shaker::continuum {

// Runs `shaker-normal-form` with this command line (argv[0] the program) and returns its
// exit status: 0 done, 1 refused or failed, 2 flags that cannot be read, 130 stopped.
// What is wrong goes to `say_error` (one line, without the program's name), or to stderr
// as "shaker-normal-form: error: ..." when none is given.
int normal_form_command(int argc, char** argv, const std::function<void(const std::string&)>& say_error = {});

}  // namespace shaker::continuum
