// spot_terrain_node: the terrain (a terrain file or the built-in default) as the latched topic
// /terrain (spot_gcs_msgs/SteppingStones, RELIABLE + TRANSIENT_LOCAL), held until SIGINT/SIGTERM
// so that late joiners get it.
//   spot_terrain_node [--terrain T.json] [--republish-after S] [--domain N] [--transport shm|udp]
//                     [--report F]
// --republish-after S: publish the terrain once more after S s (a terrain change: the planner
// re-plans). Exit 0 when stopped, 2 bad terrain file, 1 internal error.
#include <thread>

#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <terrain_io/terrain_error.h>
#include <terrain_io/terrain_file.h>
#include <terrain_io/terrain_generator.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

int main(int argc, char** argv) {
  CLI::App app{"spot_terrain_node: the terrain as the latched ROS 2 topic /terrain"};
  NodeCommon c;
  std::string terrain_path;
  double republish_after = 0.0;
  AddCommonOptions(app, c);
  app.add_option("--terrain", terrain_path, "terrain JSON (default: the built-in default terrain)");
  app.add_option("--republish-after", republish_after, "s, publish again after this (0: never), [0, 3600]")
      ->check(CLI::Range(0.0, 3600.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  InstallStopHandlers();
  NodeReport report("terrain", c.report);
  terrain_io::Terrain terrain;
  try {
    terrain = terrain_path.empty() ? terrain_io::DefaultTerrain() : terrain_io::LoadTerrainFile(terrain_path);
  } catch (const std::exception& e) {
    return report.finish(2, "bad terrain " + (terrain_path.empty() ? std::string("<default>") : terrain_path) + ": " + e.what());
  }
  try {
    Participant p(MakeParticipantOptions(c, "terrain"));
    Writer<spot_gcs_msgs::msg::SteppingStonesPubSubType> w(p, "/terrain", Qos::kLatched);
    spot_gcs_msgs::msg::SteppingStones m = ToMsg(terrain);
    auto stampNow = [&]() {  // wall clock: each publication is a new terrain version
      m.header().stamp(ToTime(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()));
    };
    stampNow();
    w.write(m);
    std::fprintf(stderr, "terrain: published %zu stones\n", terrain.stones.size());
    const auto t0 = std::chrono::steady_clock::now();
    bool republished = false;
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (republish_after > 0 && !republished &&
          std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(republish_after)) {
        stampNow();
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
