// spot_mcap_replay RUN.mcap --out DIR [--title T] [--quiet]: a run's replay from its recording
// alone. Reads the MCAP (spot_recorder_node's run.mcap, or any MCAP in rosbag2's conventions with
// these topics), decodes the last /terrain (spot_gcs_msgs/SteppingStones), the last
// /footstep_plan (spot_gcs_msgs/FootstepPlan, optional) and /sim/run_record
// (spot_gcs_msgs/RunRecord: the robot's ground-truth log and summary), writes them as a run
// folder (DIR/terrain.json, DIR/plan.json, DIR/sim.csv, DIR/summary.json) and then spot_view's
// DIR/replay.html from that folder (spot_view::WriteReplay, the same page as spot_pipeline's and
// spot_launch's runs).
// Exit 0 written; 2 bad input (not an MCAP or cut short, a topic missing, a message that does
// not decode or is not a valid terrain / log: the message names the file and the topic);
// 1 internal error.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <nlohmann/json.hpp>
#include <spot_gcs_msgs/msg/FootstepPlanPubSubTypes.h>
#include <spot_gcs_msgs/msg/RunRecordPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_io/file.h>
#include <spot_view/replay.h>
#include <terrain_io/terrain_file.h>

#include "convert.h"
#include "mcap_reader.h"

using namespace spot_bridge;
namespace fs = std::filesystem;

namespace {
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The last message on a topic, decoded as the ROS 2 type its channel's schema must name.
template <class PubSubType>
bool DecodeLast(const McapFile& f, const std::string& file, const std::string& topic, const std::string& type,
                typename PubSubType::type& out) {
  const auto msgs = f.OnTopic(topic);
  if (msgs.empty()) return false;
  const McapFile::Message& m = *msgs.back();
  const McapFile::Channel& ch = f.channels.at(m.channel_id);
  const auto schema = f.schemas.find(ch.schema_id);
  if (schema == f.schemas.end() || schema->second.name != type) {
    throw BadInput(file + ": " + topic + ": schema " + (schema == f.schemas.end() ? "none" : schema->second.name) +
                   ", expected " + type);
  }
  if (ch.message_encoding != "cdr") throw BadInput(file + ": " + topic + ": message encoding " + ch.message_encoding + ", expected cdr");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.data.size()));
  std::memcpy(payload.data, m.data.data(), m.data.size());
  payload.length = static_cast<std::uint32_t>(m.data.size());
  PubSubType t;
  if (m.data.size() < 4 || !t.deserialize(&payload, &out)) {
    throw BadInput(file + ": " + topic + ": the message (" + std::to_string(m.data.size()) + " bytes) does not decode as " + type);
  }
  return true;
}

nlohmann::json PlanJson(const spot_gcs_msgs::msg::FootstepPlan& m) {
  // footstep_planner's plan file fields that a replay reads (docs/formats.md), from the message.
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : m.steps()) {
    steps.push_back({{"left", {s.left().x(), s.left().y()}}, {"right", {s.right().x(), s.right().y()}},
                     {"left_z", s.left().z()}, {"right_z", s.right().z()},
                     {"left_stone", s.left_stone_name()}, {"right_stone", s.right_stone_name()},
                     {"moved", s.moved() == "none" ? nlohmann::json(nullptr) : nlohmann::json(s.moved())}});
  }
  return {{"status", m.status()}, {"cost", m.cost()}, {"lower_bound", m.lower_bound()}, {"gap", m.gap()},
          {"steps", steps}, {"source", "/footstep_plan"}};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_mcap_replay: the replay (replay.html) of a run from its run.mcap alone"};
  std::string file, out_dir;
  spot_view::ReplayOptions o;
  bool quiet = false;
  app.add_option("mcap", file, "the run's MCAP (spot_launch's DIR/run.mcap)")->required();
  app.add_option("--out", out_dir, "folder for terrain.json, plan.json, sim.csv, summary.json and replay.html")->required();
  app.add_option("--title", o.title, "page title (default: \"Spot replay: <mcap>\")");
  app.add_flag("--quiet", quiet, "print nothing on success");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (o.title.empty()) o.title = "Spot replay: " + file;
  try {
    const McapFile f = ReadMcapFile(file);
    spot_gcs_msgs::msg::SteppingStones tm;
    spot_gcs_msgs::msg::FootstepPlan pm;
    spot_gcs_msgs::msg::RunRecord rec;
    if (!DecodeLast<spot_gcs_msgs::msg::SteppingStonesPubSubType>(f, file, "/terrain", "spot_gcs_msgs/msg/SteppingStones", tm)) {
      throw BadInput(file + ": no message on /terrain");
    }
    if (!DecodeLast<spot_gcs_msgs::msg::RunRecordPubSubType>(f, file, "/sim/run_record", "spot_gcs_msgs/msg/RunRecord", rec)) {
      throw BadInput(file + ": no message on /sim/run_record (the robot's log: a recording of a run that ended)");
    }
    const bool has_plan =
        DecodeLast<spot_gcs_msgs::msg::FootstepPlanPubSubType>(f, file, "/footstep_plan", "spot_gcs_msgs/msg/FootstepPlan", pm) &&
        !pm.steps().empty();
    terrain_io::Terrain terrain;
    try {
      terrain = FromMsg(tm);
    } catch (const std::exception& e) {
      throw BadInput(file + ": /terrain: " + e.what());
    }
    std::string csv;
    nlohmann::json summary;
    try {
      csv = RunRecordCsv(rec);
      summary = nlohmann::json::parse(rec.summary_json());
    } catch (const std::exception& e) {
      throw BadInput(file + ": /sim/run_record: " + e.what());
    }
    if (!summary.is_object()) throw BadInput(file + ": /sim/run_record: summary_json is not a JSON object");
    summary["source"] = {{"mcap", file}, {"topics", {"/terrain", "/footstep_plan", "/sim/run_record"}}};
    const fs::path dir(out_dir);
    fs::create_directories(dir);
    const std::string terrain_json = terrain_io::TerrainToJson(terrain), summary_json = summary.dump(1) + "\n",
                      plan_json = has_plan ? PlanJson(pm).dump(1) + "\n" : std::string();
    std::vector<spot_io::FileContents> files = {{(dir / "terrain.json").string(), terrain_json},
                                                {(dir / "sim.csv").string(), csv},
                                                {(dir / "summary.json").string(), summary_json}};
    if (has_plan) files.push_back({(dir / "plan.json").string(), plan_json});
    fs::remove(dir / "plan.json");  // a plan of another run never shows with this one
    spot_io::WriteFilesAtomically(files);
    const spot_view::ReplayResult r = spot_view::WriteReplay(dir.string(), o);
    if (!quiet) {
      std::printf("spot_mcap_replay: %s (%.1f MB, %zu samples, t %.2f..%.2f s%s) from %s\n", r.path.c_str(),
                  static_cast<double>(r.bytes) / 1e6, r.log_rows, r.t0, r.t1, r.has_plan ? ", plan" : ", no plan",
                  file.c_str());
    }
    return 0;
  } catch (const McapError& e) {
    std::cerr << "spot_mcap_replay: error: " << e.what() << "\n";
    return 2;
  } catch (const BadInput& e) {
    std::cerr << "spot_mcap_replay: error: " << e.what() << "\n";
    return 2;
  } catch (const spot_view::ReplayInputError& e) {
    std::cerr << "spot_mcap_replay: error: " << file << ": the decoded run: " << e.what() << "\n";
    return 2;
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_mcap_replay: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spot_mcap_replay: internal error: " << e.what() << "\n";
    return 1;
  }
}
