#include "common/array_task.hpp"

#include <algorithm>
#include <cstdlib>

#include "common/scene_options.hpp"

namespace shaker {

std::size_t array_task_index(const std::string& flag, const std::string& spec, std::size_t count,
                             const std::string& last, const std::string& count_flag) {
  std::string text = spec, what = flag + " " + spec;
  if (spec == "slurm") {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    require(id != nullptr && *id != '\0', flag + " slurm: SLURM_ARRAY_TASK_ID is not set (not a Slurm array task)");
    text = id;
    what = flag + " slurm: SLURM_ARRAY_TASK_ID " + text;
  }
  const std::string noun = flag.substr(2);  // "--member" -> "member"
  const bool digits = !text.empty() && text.size() <= 18 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  require(digits, what + " is not a " + noun + "'s index (a whole number from 0, or slurm)");
  const unsigned long long k = std::stoull(text);
  require(k < count, what + " is past " + last + ", " + std::to_string(count - 1) + " (" + count_flag + " " +
                         std::to_string(count) + " numbers them from 0)");
  return static_cast<std::size_t>(k);
}

std::string tagged_path(const std::string& out, const std::string& tag) {
  return out.ends_with(".h5") ? out.substr(0, out.size() - 3) + "-" + tag + ".h5" : out + "-" + tag;
}

}  // namespace shaker
