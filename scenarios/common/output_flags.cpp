#include "common/output_flags.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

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

CLI::Option* add_check_flag(CLI::App& app, bool& check) {
  return app.add_flag("--check", check, "check every flag and input as for the work, then exit 0 without working");
}

void print_checked(const std::string& program, const std::string& what) {
  std::printf("%s: checked: %s; nothing run (--check)\n", program.c_str(), what.c_str());
}

CLI::Validator config_file_validator() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        // `--config --out o.h5`: the file's name was left out and the next flag taken for it.
        if (path.starts_with("--") && !std::filesystem::exists(path))
          return "no file named: " + path + " is the next flag (give --config FILE)";
        std::ifstream in(path, std::ios::binary);
        if (!in) return "cannot read " + path;
        constexpr std::size_t most = std::size_t(1) << 20;
        std::size_t line = 1, bytes = 0;
        char bom[3] = {};
        if (in.read(bom, 3) && bom[0] == '\xEF' && bom[1] == '\xBB' && bom[2] == '\xBF')
          return path + " starts with a UTF-8 byte-order mark: save it without one";
        in.clear();
        in.seekg(0);
        for (char c; in.get(c);) {
          const auto u = static_cast<unsigned char>(c);
          if (c == '\n') ++line;
          if (u < 0x20 && c != '\n' && c != '\r' && c != '\t')
            return path + " is not a text file (byte " + std::to_string(u) + " on line " + std::to_string(line) + ")";
          if (++bytes > most) return path + " is over 1 MiB: not a file of flags";
        }
        return {};
      },
      "TEXT FILE");
}

std::function<void(const std::string&)> refusal_sink(const std::string& program,
                                                     const std::function<void(const std::string&)>& say_error) {
  if (say_error) return say_error;
  return [program](const std::string& what) { std::fprintf(stderr, "%s: error: %s\n", program.c_str(), what.c_str()); };
}

}  // namespace shaker
