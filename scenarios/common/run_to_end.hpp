#pragma once
// Runs a scene's engine to t_end and reports how it ended: the summary (however the run
// ended) on stdout, warnings and what happened to the files on stderr, and the exit code
// (0 completed, 130 stopped, 1 failed). The caller has installed the stop handlers before
// claiming the run's files (box_scene.hpp), so a signal is a stop from the first file on.
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "run_scene.hpp"
#include "scene_options.hpp"
#include "shaker/io/run_files.hpp"
#include "shaker/io/run_output.hpp"

namespace shaker {

template <class Engine, class Observers>
int run_to_end(const std::string& program, const SceneOptions& o, const std::string& config, Engine& engine,
               Observers& observers, RunOutput& out, const RunFiles& files) {
  const char* name = program.c_str();
  const RunResult r = run_scene(o, config, engine, observers, out, o.resume);
  r.summary.print(stdout);
  std::fflush(stdout);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "%s: warning: %s\n", name, w.c_str());
  switch (r.end) {
    case RunEnd::completed:
      std::filesystem::remove(files.checkpoint());
      std::printf("output: %s\n", files.out().c_str());
      return 0;
    case RunEnd::stopped:
      std::fprintf(stderr, "%s: stopped at t = %g; continue with: %s --out %s --resume\n", name, engine.time(), name,
                   o.out.c_str());
      return 130;
    case RunEnd::failed:
      break;
  }
  if (r.checkpoint_time >= 0) {
    std::fprintf(stderr, "%s: error: %s (the checkpoint at t = %g is kept: %s --out %s --resume)\n", name,
                 r.error.c_str(), r.checkpoint_time, name, o.out.c_str());
  } else {
    // Nothing to continue from: keep what was written for inspection, out of the way of a
    // new run.
    std::error_code ec;
    std::filesystem::rename(files.partial(), files.out() + ".failed", ec);
    std::fprintf(stderr, "%s: error: %s (no checkpoint yet; what was written is in %s.failed)\n", name,
                 r.error.c_str(), files.out().c_str());
  }
  return 1;
}

}  // namespace shaker
