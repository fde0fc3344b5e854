#include "report.hpp"

#include <sys/utsname.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "core_latency.hpp"
#include "shaker/util/build_info.hpp"

namespace shaker::bench {

namespace {

// The value of the first "key : value" line of a /proc file that starts with `key`.
std::string proc_field(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const auto start = line.find_first_not_of(" \t", colon + 1);
      return start == std::string::npos ? "" : line.substr(start);
    }
  return "";
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

nlohmann::json machine_description() {
  utsname u{};
  uname(&u);
  return {{"cpu", proc_field("/proc/cpuinfo", "model name")},
          {"logical_cores", std::thread::hardware_concurrency()},
          {"tbb_concurrency", tbb::info::default_concurrency()},
          {"core_round_trip_ns", core_round_trip_ns()},
          {"memory", proc_field("/proc/meminfo", "MemTotal")},
          {"os", std::string(u.sysname) + " " + u.release},
          {"host", u.nodename},
          {"compiler", build_compiler()},
          {"flags", build_flags()},
          {"shaker_version", build_version()},
          {"commit", build_commit()},
          {"date", utc_now()}};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

void write_report(const std::string& path, const std::string& bench, const nlohmann::json& parameters,
                  const nlohmann::json& results) {
  if (path.empty()) return;
  const nlohmann::json doc{
      {"bench", bench}, {"machine", machine_description()}, {"parameters", parameters}, {"results", results}};
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    out << doc.dump(1) << '\n';
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

void print_build_line(const char* what) {
  std::printf("# %s: shaker %s (%s), %s, %s; %s, %u logical cores", what, build_version(), build_commit(),
              build_compiler(), build_flags(), proc_field("/proc/cpuinfo", "model name").c_str(),
              std::thread::hardware_concurrency());
  if (const double round_trip = core_round_trip_ns(); round_trip > 0)
    std::printf(", a cache line between cores 0 and 1 and back in %.0f ns", round_trip);
  std::printf("\n");
}

}  // namespace shaker::bench
