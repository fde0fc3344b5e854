#include "common/output_flags.hpp"

#include <cerrno>
#include <cstdlib>

namespace shaker {

CLI::Option* add_output_flags(CLI::App& app, std::string& out, bool& overwrite, bool& resume, bool& quiet,
                              const std::string& what) {
  CLI::Option* option = app.add_option("--out", out, "output HDF5 file")->required();
  app.add_flag("--overwrite", overwrite, "replace an existing result once the " + what + " completes");
  app.add_flag("--resume", resume, "continue the stopped " + what + " on --out from its checkpoint");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  return option;
}

CLI::Validator uint64_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return text + " is not a non-negative integer";
        errno = 0;
        std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE) return text + " is beyond 2^64 - 1 = 18446744073709551615";
        return {};
      },
      "UINT64");
}

}  // namespace shaker
