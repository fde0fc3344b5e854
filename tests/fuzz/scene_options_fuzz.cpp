// Fuzz target for the flags every scenario shares: parse_scene_options (argv and the
// --config file, CLI11 underneath) followed by validate.
//
// Input: the first line is the command line, split at spaces and tabs; everything after
// it is the text of a config file, passed as --config when it is not empty. So a seed
// with an empty first line is a config file, and a one-line seed is an argv.
//
// A bad flag or value must end in an exit code from the parser or std::invalid_argument
// from validate (what shaker-box reports on one line); anything else escaping, and every
// sanitizer finding, is a crash.
//
// The parser touches the filesystem through --config and --out (the checkpoint --resume
// looks for). Both are kept inside a private temporary directory: every --config value
// is read from the input's own config text, every --out names a run in that directory
// whose checkpoint exists, so that --resume gets past finding its checkpoint and its
// comparison of flags is fuzzed too.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "common/scene_options.hpp"
#include "shaker/io/checkpoint.hpp"

namespace fs = std::filesystem;
using namespace shaker;

namespace {

fs::path work_dir;
std::string config_path;  // the current input's config text
std::string out_path;     // the run every --out is redirected to

void remove_work_dir() {
  std::error_code ignored;
  fs::remove_all(work_dir, ignored);
}

void declare_into(CLI::App& app, SceneOptions& o) {
  add_scene_options(app, o);
  app.get_option("--out")->transform([](const std::string&) { return out_path; });
  app.get_config_ptr()->transform([](const std::string&) { return config_path; });
}

// validate() ends by calibrating the contact law (engine dem): a numerical search whose
// cost grows with the steps per contact, and which runs for hours in parts of the
// (q, steps per contact) plane (q >= 0.35 at 4.5 steps, q = 0.44 at 8, q >= 0.465 at 20)
// and at extreme t_c. Inputs there would be timeouts of the calibration, not findings
// about the parser, so the calibration runs only in the range a dense scan found fast;
// elsewhere every other check still runs. Its outcome depends on the contact spec alone,
// so it is computed once per spec.
bool calibration_is_bounded(const SceneOptions& o) {
  return o.q >= 0 && o.q <= 0.3 && o.steps_per_contact <= 50 && o.tc >= 1e-50 && o.tc <= 1e50;
}

void validate_bounded(const SceneOptions& o) {
  SceneOptions without_calibration = o;
  without_calibration.engine = "ed";
  validate(without_calibration);
  if (o.engine != "dem" || !calibration_is_bounded(o)) return;
  static std::map<std::tuple<double, double, double>, std::string> refusals;
  const ContactSpec spec = o.contact();
  const auto key = std::make_tuple(spec.restitution, spec.contact_time, spec.steps_per_contact);
  auto it = refusals.find(key);
  if (it == refusals.end()) {
    std::string refusal;
    try {
      calibrated_law(spec);
    } catch (const std::invalid_argument& e) {
      refusal = e.what();
    }
    it = refusals.emplace(key, refusal).first;
  }
  if (!it->second.empty()) throw std::invalid_argument(it->second);
}

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\r') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(word);
  return words;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string pattern = (fs::temp_directory_path() / "shaker-fuzz-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) {
    std::perror("mkdtemp");
    std::abort();
  }
  work_dir = pattern;
  std::atexit(remove_work_dir);
  config_path = (work_dir / "input.ini").string();
  out_path = (work_dir / "run.h5").string();

  // The checkpoint --resume finds: the flags of a run with the defaults.
  SceneOptions o;
  std::string config;
  const char* argv[] = {"shaker-fuzz", "--out", out_path.c_str()};
  auto declare = [&](CLI::App& app) { declare_into(app, o); };
  if (parse_scene_options(declare, 3, const_cast<char**>(argv), o, config)) std::abort();
  write_checkpoint(checkpoint_path_for(out_path), config, {}, [](hid_t) {});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto eol = input.find('\n');
  const std::string line = input.substr(0, eol);
  const std::string config_text = eol == std::string::npos ? "" : input.substr(eol + 1);
  { std::ofstream(config_path, std::ios::binary | std::ios::trunc) << config_text; }

  std::vector<std::string> args = split_words(line);
  args.insert(args.begin(), "shaker-fuzz");
  if (!config_text.empty()) args.insert(args.end(), {"--config", config_path});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  SceneOptions o;
  std::string config;
  auto declare = [&](CLI::App& app) { declare_into(app, o); };
  if (parse_scene_options(declare, static_cast<int>(args.size()), argv.data(), o, config)) return 0;
  try {
    validate_bounded(o);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
