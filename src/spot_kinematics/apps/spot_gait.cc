// spot_gait: crawl gait (four-foot stances + joint targets) from a front-foot pair plan.
//   spot_gait --plan plan.json --terrain terrain.json --out gait.json [--svg gait.svg]
//             [--urdf spot.urdf] [--height 0.45] [--com-margin 0.02]
// Exit codes: 0 gait written; 2 bad input (arguments, URDF, plan, terrain); 3 gait cannot be
// built (the failing plan step, foot and reason go to stderr, the partial gait to --out).
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "spot_kinematics/gait.h"
#include "spot_kinematics/model.h"

int main(int argc, char** argv) {
  using namespace spot_kinematics;
  CLI::App app{"Crawl gait for Spot from a GCS front-foot pair plan"};
  std::string plan_path, terrain_path, out_path, urdf_path = defaultUrdfPath();
  GaitOptions opt;
  app.add_option("--plan", plan_path, "plan JSON written by footstep_plan")->required();
  app.add_option("--terrain", terrain_path, "terrain JSON (stones)")->required();
  app.add_option("--out", out_path, "gait JSON to write")->required();
  std::string svg_path;
  app.add_option("--svg", svg_path, "SVG picture of the gait to write (also on failure)");
  app.add_option("--urdf", urdf_path, "Spot URDF")->capture_default_str();
  app.add_option("--height", opt.body.height, "body height above the mean foothold (m)")
      ->capture_default_str();
  app.add_option("--com-margin", opt.com_margin, "CoM margin inside the support triangle (m)")
      ->capture_default_str();
  app.add_option("--max-yaw-change", opt.max_yaw_change,
                 "max body-yaw change between consecutive body poses (rad)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    const Model model = loadModel(urdf_path);
    const Terrain terrain = loadTerrain(terrain_path);
    const PairPlan plan = loadPlan(plan_path, &terrain);
    const GaitResult gait = buildGait(model, plan, terrain, opt);
    std::ofstream out(out_path);
    if (!out) {
      std::cerr << "spot_gait: cannot write '" << out_path << "'\n";
      return 2;
    }
    out << gaitToJson(model, gait) << "\n";
    if (!svg_path.empty()) {
      std::ofstream svg(svg_path);
      if (!svg) {
        std::cerr << "spot_gait: cannot write '" << svg_path << "'\n";
        return 2;
      }
      svg << gaitToSvg(model, gait, terrain);
    }
    if (!gait.is_success()) {
      std::cerr << "spot_gait: gait cannot be built: " << gait.message << "\n";
      return 3;
    }
    std::cout << "spot_gait: " << gait.stances.size() << " stances from " << plan.steps.size()
              << " plan steps (" << gait.hind_steps_skipped << " hind steps skipped, "
              << gait.catch_up_steps << " catch-up steps) -> " << out_path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "spot_gait: " << e.what() << "\n";
    return 2;
  }
}
