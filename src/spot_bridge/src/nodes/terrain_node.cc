// spot_terrain_node: the terrain (a terrain file or the built-in default) as the latched topic
// /terrain (spot_gcs_msgs/SteppingStones, RELIABLE + TRANSIENT_LOCAL), held until SIGINT/SIGTERM
// so that late joiners get it.
//   spot_terrain_node [--terrain T.json] [--out DIR] [--republish-after S] [--domain N]
//                     [--transport shm|udp] [--report F]
//   spot_terrain_node --octomap scene.bt --start-left x,y --start-right x,y --goal x0,y0,x1,y1
// --octomap: the stones extracted from an OctoMap (.bt/.ot) with terrain_io's defaults (as
// octomap_to_terrain without options), with the given start feet and goal rectangle.
// --republish-after S: publish the terrain once more after S s (a terrain change: the planner
// re-plans). --out DIR: the terrain also written to DIR/terrain.json (terrain_io's format, as
// spot_pipeline's run folder has it). Exit 0 when stopped, 2 bad terrain file, 1 internal error.
#include <cmath>
#include <filesystem>
#include <thread>

#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_io/file.h>
#include <terrain_io/octomap_io.h>
#include <terrain_io/stone_extraction.h>
#include <terrain_io/terrain_error.h>
#include <terrain_io/terrain_file.h>
#include <terrain_io/terrain_generator.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

int main(int argc, char** argv) {
  CLI::App app{"spot_terrain_node: the terrain as the latched ROS 2 topic /terrain"};
  NodeCommon c;
  std::string terrain_path, octomap_path, out_dir;
  std::vector<double> start_left, start_right, goal;
  double republish_after = 0.0;
  AddCommonOptions(app, c);
  app.add_option("--terrain", terrain_path, "terrain JSON (default: the built-in default terrain)");
  auto* oct = app.add_option("--octomap", octomap_path, "OctoMap scene (.bt or .ot): stones extracted from it");
  auto* sl = app.add_option("--start-left", start_left, "with --octomap: start of the left front foot, x,y")->delimiter(',')->expected(2);
  auto* sr = app.add_option("--start-right", start_right, "with --octomap: start of the right front foot, x,y")->delimiter(',')->expected(2);
  auto* g = app.add_option("--goal", goal, "with --octomap: goal rectangle x0,y0,x1,y1")->delimiter(',')->expected(4);
  oct->needs(sl)->needs(sr)->needs(g);
  sl->needs(oct);
  sr->needs(oct);
  g->needs(oct);
  app.add_option("--out", out_dir, "write the terrain to this folder's terrain.json");
  app.add_option("--republish-after", republish_after, "s, publish again after this (0: never), [0, 3600]")
      ->check(FiniteRange(0.0, 3600.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  InstallStopHandlers();
  NodeReport report("terrain", c.report);
  terrain_io::Terrain terrain;
  try {
    if (!octomap_path.empty() && !terrain_path.empty()) throw std::invalid_argument("--terrain and --octomap exclude each other");
    if (!octomap_path.empty()) {
      for (double v : start_left) if (!std::isfinite(v)) throw std::invalid_argument("--start-left: not finite");
      for (double v : start_right) if (!std::isfinite(v)) throw std::invalid_argument("--start-right: not finite");
      for (double v : goal) if (!std::isfinite(v)) throw std::invalid_argument("--goal: not finite");
      const double x0 = std::min(goal[0], goal[2]), x1 = std::max(goal[0], goal[2]);
      const double y0 = std::min(goal[1], goal[3]), y1 = std::max(goal[1], goal[3]);
      if (!(x1 > x0 && y1 > y0)) throw std::invalid_argument("--goal: the rectangle has no area");
      const terrain_io::OctomapHeightMap map = terrain_io::ReadOctomapHeightMap(octomap_path);
      const terrain_io::StoneExtraction ex = terrain_io::ExtractStones(map.height_map, terrain_io::StoneExtractionOptions{}, octomap_path);
      terrain.stones = ex.stones;
      terrain.start = {{start_left[0], start_left[1]}, {start_right[0], start_right[1]}};
      terrain.goal = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      terrain_io::ValidateTerrain(terrain, octomap_path + " (extracted stones)");
    } else {
      terrain = terrain_path.empty() ? terrain_io::DefaultTerrain() : terrain_io::LoadTerrainFile(terrain_path);
    }
  } catch (const std::exception& e) {
    const std::string src = !octomap_path.empty() ? octomap_path : terrain_path.empty() ? std::string("<default>") : terrain_path;
    return report.finish(2, "bad terrain " + src + ": " + e.what());
  }
  try {
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      spot_io::WriteFileAtomically((std::filesystem::path(out_dir) / "terrain.json").string(), terrain_io::TerrainToJson(terrain));
    }
    Participant p(MakeParticipantOptions(c, "terrain"));
    Writer<spot_gcs_msgs::msg::SteppingStonesPubSubType> w(p, "/terrain", Qos::kLatched);
    spot_gcs_msgs::msg::SteppingStones m = ToMsg(terrain);
    auto stamp_now = [&]() {  // wall clock: each publication is a new terrain version
      m.header().stamp(ToTime(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()));
    };
    stamp_now();
    w.write(m);
    std::fprintf(stderr, "terrain: published %zu stones\n", terrain.stones.size());
    const auto t0 = std::chrono::steady_clock::now();
    bool republished = false;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (republish_after > 0 && !republished &&
          std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(republish_after)) {
        stamp_now();
        w.write(m);
        republished = true;
        std::fprintf(stderr, "terrain: published again\n");
      }
    }
    report.add(w.stats());
    report.extra()["stones"] = terrain.stones.size();
    return report.finish(0, "");
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}
