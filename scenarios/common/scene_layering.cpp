// The layering of a scene's flags: its preset's values under the user's (command line and
// --config), and a stopped run's flags under a --resume; and the check that a resumed run
// keeps its trajectory's flags.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/output_flags.hpp"
#include "scene_options.hpp"
#include "shaker/io/checkpoint.hpp"
#include "shaker/io/h5_file.hpp"
#include "shaker/init/state_file.hpp"
#include "shaker/io/run_files.hpp"

namespace shaker {

namespace {

// A stopped run's flags as this build names them. The older builds' flags differ in two
// ways: a flag whose default changed after it was introduced is absent where the run used
// its first default (--adapt-skin, first false), and --contact-model (plain or matched) is
// now --contact-law (linear or matched).
std::string flags_of_this_build(const std::string& stored, const CLI::App& app) {
  std::string out;
  std::istringstream in(stored);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("contact-model=")) {
      std::string value = line.substr(line.find('=') + 1);
      if (value == "plain") value = std::string(LinearSpringDashpot::name);
      if (value == "\"plain\"") value = "\"" + std::string(LinearSpringDashpot::name) + "\"";
      line = "contact-law=" + value;
    }
    out += line + "\n";
  }
  for (const auto& [key, first_default] : {std::pair<std::string, std::string>{"adapt-skin", "false"}})
    if (app.get_option_no_throw("--" + key) != nullptr && out.find("\n" + key + "=") == std::string::npos &&
        !out.starts_with(key + "="))
      out += key + "=" + first_default + "\n";
  return out;
}

}  // namespace

namespace {

// Runs one of CLI11's parses of `app` (the command line, or a config text) and says its
// refusal in one line: nullopt, or the exit code.
template <class Parse>
std::optional<int> parse_into(CLI::App& app, Parse&& parse) {
  const std::string& name = app.get_name();
  try {
    parse();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ConfigError& e) {
    // CLI11 words an unknown key (or section.key) as "INI was not able to parse <key>".
    const std::string what = e.what(), prefix = "INI was not able to parse ";
    std::string key = what.starts_with(prefix) ? what.substr(prefix.size()) : std::string();
    if (key.ends_with(".++") || key.ends_with(".--"))  // CLI11's marks of a section's start and end
      throw FlagsRefused(name, "--config: unknown section [" + key.substr(0, key.size() - 3) +
                                   "] (the flags take no sections)", 2);
    if (!key.empty())
      throw FlagsRefused(name, "--config: unknown key " + key + " (keys are the long flags, without --)", 2);
    throw FlagsRefused(name, "--config: " + what, 2);
  } catch (const CLI::ParseError& e) {
    throw FlagsRefused(name, e.what(), 2);
  } catch (const std::out_of_range&) {
    // CLI11 reads the value of a negated switch (--no-adapt-skin=N) with std::stoll and
    // lets its range error through.
    std::string switches;
    for (const CLI::Option* option : app.get_options())
      for (const std::string& negated : option->get_fnames()) switches += (switches.empty() ? "--" : ", --") + negated;
    throw FlagsRefused(name, "a value given to " + switches + " is out of range: a switch takes true or false", 2);
  }
  // CLI11 reads an empty value as 0 (`--q ''` would run an elastic gas).
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& value : option->results())
      if (value.find_first_not_of(" \t") == std::string::npos && option->get_type_size() != 0)
        throw FlagsRefused(name, option->get_name() + " has an empty value", 2);
  }
  return std::nullopt;
}

}  // namespace

// A value as the comparison of a resumed run's flags sees it: numbers (and lists of
// them) by value, so that 200.0 is 200; anything else as written.
std::string canonical_value(const std::string& text) {
  std::string out, token;
  auto flush = [&]() -> bool {
    if (token.empty()) return true;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return false;
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out += buffer;
    out += ' ';
    token.clear();
    return true;
  };
  for (const char c : text) {
    if (c == '[' || c == ']' || c == ',' || c == ' ' || c == '"') {
      if (!flush()) return text;
    } else {
      token += c;
    }
  }
  return flush() ? out : text;
}

// key=value lines of a CLI11 config text, without the keys a resumed run may change:
// key -> (value as written, value as compared).
std::map<std::string, std::pair<std::string, std::string>> trajectory_keys(const std::string& config) {
  // --out too: the checkpoint was found through it, whatever its spelling (rel.h5,
  // ./rel.h5, its absolute path, a link to it).
  static const std::set<std::string> free = {"t-end", "threads", "quiet", "resume", "checkpoint-every",
                                             "overwrite", "config", "stop-at", "out", "check"};
  std::map<std::string, std::pair<std::string, std::string>> keys;
  std::istringstream in(config);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    const std::string value = line.substr(eq + 1);
    if (!free.count(key)) keys[key] = {value, canonical_value(value)};
  }
  return keys;
}

namespace {


// Every flag in effect as a config file. Unset optional flags (written as an empty
// string) are left out so that the text parses back to the same options.
std::string config_text_of(const CLI::App& app) {
  std::istringstream in(app.config_to_str(true, false));
  std::string text;
  for (std::string line; std::getline(in, line);)
    if ((line.size() < 3 || line.compare(line.size() - 3, 3, "=\"\"") != 0) && !line.starts_with("check="))
      text += line + "\n";
  return text;
}

// The value of `key` in effect before the command line: its last line in `defaults`
// ("key=value", the value perhaps quoted as a --config file's), or nan.
double default_value(const std::vector<std::pair<std::string, std::string>>& defaults, const std::string& key) {
  for (auto it = defaults.rbegin(); it != defaults.rend(); ++it)
    if (it->first == key) {
      std::string value = it->second.substr(it->second.find('=') + 1);
      std::erase(value, '"');
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      return end != value.c_str() && *end == '\0' ? v : std::nan("");
    }
  return std::nan("");
}

// A value in effect: the user's (command line or --config), else the defaults', else the
// flag's own default. NaN where it is not a number.
double value_in_effect(const CLI::App& first, const std::vector<std::pair<std::string, std::string>>& defaults,
                       const std::string& key) {
  const CLI::Option* flag = first.get_option_no_throw("--" + key);
  if (flag == nullptr) return std::nan("");
  if (flag->count() > 0) {
    try {
      return flag->as<double>();
    } catch (const CLI::Error&) {
      return std::nan("");
    }
  }
  const double value = default_value(defaults, key);
  if (!std::isnan(value)) return value;
  char* end = nullptr;
  const std::string text = flag->get_default_str();
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : std::nan("");
}

// A preset that keeps N (ScenePreset::held_count): the box's width from the density and
// height in effect, unless --lx is set. A --n given is the count held, at the preset's
// density (which --n otherwise replaces).
void hold_count(const CLI::App& first, const ScenePreset& preset,
                std::vector<std::pair<std::string, std::string>>& defaults) {
  if (first.get_option("--lx")->count() > 0 ||
      std::any_of(defaults.begin(), defaults.end(), [](const auto& d) { return d.first == "lx"; }))
    return;
  // The preset's own lines under the defaults: those a flag of the user's excluded (its
  // --n0 under a --n) still say the density the count is held at.
  std::vector<std::pair<std::string, std::string>> layered;
  for (const std::string& line : preset.flags) layered.emplace_back(line.substr(0, line.find('=')), line);
  layered.insert(layered.end(), defaults.begin(), defaults.end());
  auto in_effect = [&](const std::string& key) { return value_in_effect(first, layered, key); };
  const CLI::Option* n = first.get_option("--n");
  const double configured = default_value(defaults, "n");
  const double count = n->count() > 0 ? n->as<double>() : std::isnan(configured) ? double(preset.held_count) : configured;
  const double n0 = in_effect("n0"), ly = in_effect("ly");
  // Left to validation when the density or height is not a positive number.
  if (!(n0 > 0) || !(ly > 0) || !std::isfinite(count / (n0 * ly))) return;
  char lx[40];
  std::snprintf(lx, sizeof lx, "lx=%.12g", count / (n0 * ly));
  defaults.emplace_back("lx", lx);
}

// Bins along the periodic x that the user did not set (a flag's default, a preset's) and
// that do not tile the box in effect become the nearest width that does, so that the
// recorded flags say what the run does. A width the user set is checked as given
// (require_whole_bins).
void fit_bins_along_x(const CLI::App& first, std::vector<std::pair<std::string, std::string>>& defaults) {
  const double lx = value_in_effect(first, defaults, "lx");
  if (!(lx > 0) || !std::isfinite(lx)) return;
  for (const char* key : {"rho-bin", "phase-bin"}) {
    const CLI::Option* flag = first.get_option_no_throw(std::string("--") + key);
    if (flag == nullptr || flag->count() > 0) continue;
    const double width = value_in_effect(first, defaults, key);
    if (!(width > 0) || !(width <= lx)) continue;  // left to validation
    const double bins = std::round(lx / width);
    if (std::abs(lx / width - bins) <= 1e-9 * bins) continue;
    char line[64];
    std::snprintf(line, sizeof line, "%s=%.12g", key, lx / bins);
    std::erase_if(defaults, [&](const auto& d) { return d.first == key; });
    defaults.emplace_back(key, line);
  }
}

// The program attribute of a run's file ("" if the file or the attribute is not there, or
// it cannot be read).
std::string program_of(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  try {
    const h5::File f = h5::File::open_read(path);
    const h5::Handle root = h5::open_group(f.id(), "/");
    return h5::has_attribute(root.get(), "program") ? h5::read_string_attribute(root.get(), "program") : "";
  } catch (const std::exception&) {
    return "";
  }
}

// Parses the flags again, as one config text: `defaults` (key, config line; in order)
// under the flags the user gave, on the command line or in a --config file (as the first
// parse layered those two). `config_text` receives the flags in effect.
std::optional<int> parse_over(const std::function<void(CLI::App&)>& declare, const CLI::App& first,
                              std::vector<std::pair<std::string, std::string>> defaults, std::string& config_text,
                              const ScenePreset* held = nullptr) {
  if (held != nullptr && held->held_count > 0) hold_count(first, *held, defaults);
  fit_bins_along_x(first, defaults);
  std::string layered;
  for (const auto& [key, line] : defaults) {
    const CLI::Option* flag = first.get_option_no_throw("--" + key);
    if (flag == nullptr || flag->count() == 0) layered += line + "\n";
  }
  // Written as CLI11 reads a config: only the flags given (--config and --help are not
  // configurable and stay out).
  layered += first.config_to_str(false, false);
  CLI::App second;
  declare(second);
  std::istringstream in(layered);
  if (auto code = parse_into(second, [&] { second.parse_from_stream(in); })) return code;
  config_text = config_text_of(second);
  return std::nullopt;
}

// The preset's flags as defaults, less those that a flag the user gave excludes (a
// preset's --n0 under the user's --n).
std::vector<std::pair<std::string, std::string>> preset_defaults(const CLI::App& first, const ScenePreset& preset) {
  std::set<std::string> excluded;
  for (const CLI::Option* option : first.get_options())
    if (option->count() > 0)
      for (const CLI::Option* other : option->get_excludes()) excluded.insert(other->get_single_name());
  std::vector<std::pair<std::string, std::string>> defaults;
  for (const std::string& line : preset.flags) {
    const std::string key = line.substr(0, line.find('='));
    if (!excluded.count(key)) defaults.emplace_back(key, line);
  }
  return defaults;
}

}  // namespace

std::optional<int> parse_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                       SceneOptions& o, std::string& config_text,
                                       const std::vector<ScenePreset>& presets) {
  try {
    return read_scene_options(declare, argc, argv, o, config_text, presets);
  } catch (const FlagsRefused& e) {
    std::fprintf(stderr, "%s: error: %s\n", e.program.c_str(), e.what());
    return e.status;
  }
}

namespace {

// The flags of the command line `first` layered over a preset's or a stopped run's.
std::optional<int> layer_under_command_line(const std::function<void(CLI::App&)>& declare, const CLI::App& first,
                                            const SceneOptions& o, std::string& config_text,
                                            const std::vector<ScenePreset>& presets) {
  if (!o.resume) {
    if (presets.empty()) {
      // Parsed again only where a bin's default must be fitted to the box.
      std::vector<std::pair<std::string, std::string>> fitted;
      fit_bins_along_x(first, fitted);
      return fitted.empty() ? std::nullopt : parse_over(declare, first, fitted, config_text);
    }
    const ScenePreset& preset = find_preset(presets, o.preset);
    return parse_over(declare, first, preset_defaults(first, preset), config_text, &preset);
  }

  // Parse again on top of the checkpointed run's flags (its preset's among them).
  const std::string name = first.get_name();
  const std::string checkpoint = checkpoint_path_for(RunFiles::resolve(o.out));
  // Another program's stopped run: its flags would read as unknown keys of this one's.
  if (const std::string writer = program_of(RunFiles::resolve(o.out) + ".partial");
      !writer.empty() && writer != "shaker" && writer != name) {
    throw FlagsRefused(name, "--resume: " + o.out + " is a stopped " + writer + " run, not a " + name +
                                 " one: continue it with " + writer, 1);
  }
  std::string stored;
  try {
    stored = read_checkpoint_config(checkpoint);
  } catch (const std::exception& e) {
    throw FlagsRefused(name, std::filesystem::exists(checkpoint) ? "--resume: " + std::string(e.what())
                                                                 : "--resume: no checkpoint " + checkpoint, 1);
  }
  stored = flags_of_this_build(stored, first);
  // The stopped run's flags become the defaults, less its own --stop-at, which is spent
  // (a new one may be given).
  std::vector<std::pair<std::string, std::string>> defaults;
  {
    std::istringstream in(stored);
    for (std::string line; std::getline(in, line);)
      if (const auto eq = line.find('='); eq != std::string::npos && !line.starts_with("stop-at="))
        defaults.emplace_back(line.substr(0, eq), line);
  }
  if (auto code = parse_over(declare, first, defaults, config_text)) return code;
  const auto was = trajectory_keys(stored), now = trajectory_keys(config_text);
  for (const auto& [key, value] : now) {
    const auto it = was.find(key);
    // A flag newer than the stopped run left it at the flag's default.
    if (it == was.end())
      if (const CLI::Option* flag = first.get_option_no_throw("--" + key);
          flag != nullptr && canonical_value(flag->get_default_str()) == value.second)
        continue;
    if (it == was.end() || it->second.second != value.second) {
      throw FlagsRefused(name, "--resume: --" + key + " " + value.first + " differs from the checkpointed run's " +
                                   (it == was.end() ? std::string("(unset)") : it->second.first), 1);
    }
  }
  return std::nullopt;
}

// The number of disks --initial-state starts the run with: the file's, or a continued
// run's own (its checkpoint's: the file may be gone). The flags that would set the disks
// otherwise are refused beside it; --n, if given, must be the file's count.
std::size_t initial_state_count(const CLI::App& first, const SceneOptions& o) {
  const std::string name = first.get_name(), file = o.initial_state_file;
  if (o.resume) {
    const std::string checkpoint = checkpoint_path_for(RunFiles::resolve(o.out));
    const LoadedCheckpoint saved = read_checkpoint(checkpoint);
    const h5::Handle engine = h5::open_group(saved.file.id(), "/engine");
    return h5::length(engine.get(), "x");
  }
  for (const char* flag : {"--n0", "--nucleus", "--nucleus-density", "--initial-temperature"})
    if (first.count(flag) > 0)
      throw FlagsRefused(name, std::string(flag) + " cannot be given with --initial-state " + file +
                                   ": the file's disks are the start", 2);
  std::size_t count = 0;
  try {
    count = state_file_count(file);
  } catch (const std::invalid_argument& e) {
    throw FlagsRefused(name, "--initial-state " + std::string(e.what()), 2);
  }
  if (o.n && *o.n != count)
    throw FlagsRefused(name, "--n " + std::to_string(*o.n) + " is not the " + std::to_string(count) +
                                 " disks of --initial-state " + file, 2);
  return count;
}

}  // namespace

std::optional<int> read_scene_options(const std::function<void(CLI::App&)>& declare, int argc, char** argv,
                                      SceneOptions& o, std::string& config_text,
                                      const std::vector<ScenePreset>& presets) {
  CLI::App first;
  declare(first);
  if (auto code = parse_into(first, [&] { first.parse(argc, argv); })) return code;
  config_text = config_text_of(first);
  if (auto code = layer_under_command_line(declare, first, o, config_text, presets)) return code;
  if (!o.initial_state_file.empty()) o.initial_state_count = initial_state_count(first, o);
  return std::nullopt;
}

}  // namespace shaker
