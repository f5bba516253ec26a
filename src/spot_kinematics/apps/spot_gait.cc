// spot_gait: crawl gait (four-foot stances + joint targets) from a front-foot pair plan.
//   spot_gait --plan plan.json --terrain terrain.json --out gait.json [--svg gait.svg]
//             [--urdf spot.urdf] [--height 0.45] [--com-margin 0.02] [--max-yaw-change 0.18]
// Exit codes: 0 gait written; 1 internal error; 2 bad input (arguments or an option out of its
// range, URDF, plan, terrain: terrain_io's reader, the plan checked against the terrain; an
// --out/--svg that cannot be written or is one of the inputs: checked before any work); 3 gait
// cannot be built (the failing plan step, foot and reason go to stderr; nothing is written).
// --out and --svg are written as a unit (both or neither) and never partially.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "spot_io/file.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/model.h"

namespace {

constexpr int kOk = 0, kInternal = 1, kBadInput = 2, kNoGait = 3;

// Option ranges (documented in src/spot_kinematics/README.md).
struct Range {
  const char* flag;
  double value, lo, hi;
  bool open_low;
  const char* unit;
};

// The first option outside its range, as a message, or "".
std::string CheckRanges(const std::vector<Range>& ranges) {
  for (const Range& r : ranges) {
    const double v = r.value;
    if (std::isfinite(v) && (r.open_low ? v > r.lo : v >= r.lo) && v <= r.hi) continue;
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "%s must be in %s%g, %g] %s, got %g", r.flag,
                  r.open_low ? "(" : "[", r.lo, r.hi, r.unit, v);
    return buffer;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace spot_kinematics;
  CLI::App app{"Crawl gait for Spot from a GCS front-foot pair plan"};
  std::string plan_path, terrain_path, out_path, urdf_path = DefaultUrdfPath();
  GaitOptions opt;
  app.add_option("--plan", plan_path, "plan JSON written by footstep_plan")->required();
  app.add_option("--terrain", terrain_path, "terrain JSON the plan was made on")->required();
  app.add_option("--out", out_path, "gait JSON to write")->required();
  std::string svg_path;
  app.add_option("--svg", svg_path, "SVG picture of the gait to write");
  app.add_option("--urdf", urdf_path, "Spot URDF")->capture_default_str();
  app.add_option("--height", opt.body.height, "body height above the mean foothold, in [0.1, 0.8] m")
      ->capture_default_str();
  app.add_option("--com-margin", opt.com_margin,
                 "CoM margin inside the support triangle, in [0, 0.2] m")
      ->capture_default_str();
  app.add_option("--max-yaw-change", opt.max_yaw_change,
                 "max body-yaw change between consecutive body poses, in (0, 3.1416] rad")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  }
  const std::string range_error = CheckRanges({
      {"--height", opt.body.height, 0.1, 0.8, false, "m"},
      {"--com-margin", opt.com_margin, 0.0, 0.2, false, "m"},
      {"--max-yaw-change", opt.max_yaw_change, 0.0, 3.1416, true, "rad"},
  });
  if (!range_error.empty()) {
    std::cerr << "spot_gait: bad input: " << range_error << "\n";
    return kBadInput;
  }
  try {
    std::vector<spot_io::FileArg> outputs{{"--out", out_path}};
    if (app.count("--svg") > 0) outputs.push_back({"--svg", svg_path});
    spot_io::CheckOutputs(outputs,
                          {{"--plan", plan_path}, {"--terrain", terrain_path}, {"--urdf", urdf_path}});
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_gait: bad input: " << e.what() << "\n";
    return kBadInput;
  }
  Model model;
  Terrain terrain;
  PairPlan plan;
  try {
    model = LoadModel(urdf_path);
    terrain = LoadTerrain(terrain_path);
    plan = LoadPlan(plan_path, &terrain);  // checked against the terrain
  } catch (const std::exception& e) {  // UrdfError, InputError
    std::cerr << "spot_gait: bad input: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    const GaitResult gait = BuildGait(model, plan, terrain, opt);
    if (!gait.is_success()) {
      std::cerr << "spot_gait: gait cannot be built: " << gait.message << "; nothing written\n";
      return kNoGait;
    }
    const std::string json = GaitToJson(model, gait) + "\n";
    const std::string svg = svg_path.empty() ? "" : GaitToSvg(model, gait, terrain);
    std::vector<spot_io::FileContents> files{{out_path, json}};
    if (!svg_path.empty()) files.push_back({svg_path, svg});
    spot_io::WriteFilesAtomically(files);
    std::cout << "spot_gait: " << gait.stances.size() << " stances from " << plan.steps.size()
              << " plan steps (" << gait.hind_steps_skipped << " hind steps skipped, "
              << gait.catch_up_steps << " catch-up steps) -> " << out_path << "\n";
    return kOk;
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_gait: cannot write the output: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "spot_gait: internal error: " << e.what() << "\n";
    return kInternal;
  }
}
