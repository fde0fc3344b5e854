// ARCHITECTURE.md's scene recipe followed to a minimal scene: a flag of its own, its
// observers and one call to run_box_scene. The suite builds it and runs it with each
// engine (recipe_scene_test.sh).
#include <cstdio>
#include <string>
#include <tuple>

#include "common/box_scene.hpp"
#include "shaker/observe/collisions.hpp"
#include "shaker/observe/temperature.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::string label;
  auto declare = [&](CLI::App& app) { app.add_option("--label", label, "a line printed before the run"); };
  return scene_main("shaker-recipe-scene", "a minimal scene", argc, argv, declare,
                    [&](const SceneOptions& o, const std::string& config) {
                      if (!label.empty()) std::printf("label: %s\n", label.c_str());
                      return run_box_scene("shaker-recipe-scene", o, config,
                                           std::tuple{TemperatureObserver{}, CollisionObserver{}});
                    });
}
