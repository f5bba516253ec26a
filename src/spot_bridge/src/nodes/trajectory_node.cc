// spot_trajectory_node: /terrain + /footstep_plan -> crawl gait (spot_kinematics) -> reference
// (spot_control's trajectory from the gait: spot_pipeline's default "gait" tracker) -> the
// latched /reference (spot_gcs_msgs/ReferenceTrajectory, what a joint-level tracker needs) and
// /reference/joint_trajectory (trajectory_msgs/JointTrajectory, the joints only, for generic
// tools). Rebuilt on every new plan. With --out DIR: DIR/gait.json and DIR/gait.svg.
//   spot_trajectory_node [--out DIR] [--plan-shrink 0.03] [--once] [--domain N] [--transport ..]
// --plan-shrink must be the planner's (the gait is built on the stones the plan was made on).
// Exit 0 when stopped (or after the first reference with --once), 3 no gait, 4 no plan within
// --wait-timeout, 2 bad option or plan, 1 internal error.
#include <filesystem>

#include <spot_control/gait_trajectory.h>
#include <spot_gcs_msgs/msg/FootstepPlanPubSubTypes.h>
#include <spot_gcs_msgs/msg/ReferenceTrajectoryPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_io/file.h>
#include <spot_kinematics/gait.h>
#include <spot_pipeline/pipeline.h>
#include <trajectory_msgs/msg/JointTrajectoryPubSubTypes.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

namespace {
bool SamePoint(const geometry_msgs::msg::Point& a, const geometry_msgs::msg::Point& b) {
  return a.x() == b.x() && a.y() == b.y() && a.z() == b.z();
}
bool SameSteps(const spot_gcs_msgs::msg::FootstepPlan& a, const spot_gcs_msgs::msg::FootstepPlan& b) {
  if (a.steps().size() != b.steps().size()) return false;
  for (std::size_t i = 0; i < a.steps().size(); ++i) {
    const auto &x = a.steps()[i], &y = b.steps()[i];
    if (!SamePoint(x.left(), y.left()) || !SamePoint(x.right(), y.right()) ||
        x.left_stone() != y.left_stone() || x.right_stone() != y.right_stone()) {
      return false;
    }
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_trajectory_node: /footstep_plan -> gait -> /reference"};
  NodeCommon c;
  std::string out_dir;
  double plan_shrink = spot_pipeline::PipelineOptions{}.plan_shrink;
  bool once = false;
  AddCommonOptions(app, c);
  app.add_option("--out", out_dir, "write gait.json and gait.svg into this folder");
  app.add_option("--plan-shrink", plan_shrink, "m, the planner's stone shrink, [0, 0.2]")
      ->check(FiniteRange(0.0, 0.2))->capture_default_str();
  app.add_flag("--once", once, "exit after the first reference");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  InstallStopHandlers();
  NodeReport report("trajectory", c.report);
  try {
    const spot_pipeline::PipelineOptions po;  // the gait and gait-trajectory options of spot_pipeline
    const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
    Participant p(MakeParticipantOptions(c, "trajectory"));
    Reader<spot_gcs_msgs::msg::SteppingStonesPubSubType> terrain_in(p, "/terrain", Qos::kLatched);
    Reader<spot_gcs_msgs::msg::FootstepPlanPubSubType> plan_in(p, "/footstep_plan", Qos::kLatched);
    Writer<spot_gcs_msgs::msg::ReferenceTrajectoryPubSubType> ref_out(p, "/reference", Qos::kLatched);
    Writer<trajectory_msgs::msg::JointTrajectoryPubSubType> jt_out(p, "/reference/joint_trajectory", Qos::kLatched);
    auto finish = [&](int code, const std::string& msg) {
      report.add(terrain_in.stats());
      report.add(plan_in.stats());
      report.add(ref_out.stats());
      report.add(jt_out.stats());
      return report.finish(code, msg);
    };
    spot_gcs_msgs::msg::SteppingStones tm;
    spot_gcs_msgs::msg::FootstepPlan pm, last_plan;
    bool have_last = false;
    long long last_terrain_stamp = -1;
    if (!WaitFor(terrain_in, tm, c.wait_timeout)) {
      return g_stop ? finish(0, "") : finish(4, "no /terrain within the wait timeout");
    }
    for (;;) {
      bool got = false;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(c.wait_timeout);
      while (!g_stop.load() && !(got = plan_in.take(pm, std::chrono::milliseconds(50)))) {
        terrain_in.take(tm);  // keep the newest terrain
        if (once && std::chrono::steady_clock::now() > deadline) return finish(4, "no /footstep_plan within the wait timeout");
      }
      if (!got) break;
      terrain_in.take(tm);
      // The same plan again (a restarted planner re-plans the same terrain): keep the reference
      // the controller is tracking.
      if (have_last && SameSteps(pm, last_plan) && Nanoseconds(tm.header().stamp()) == last_terrain_stamp) {
        std::fprintf(stderr, "trajectory: the same plan again, reference kept\n");
        continue;
      }
      last_plan = pm;
      last_terrain_stamp = Nanoseconds(tm.header().stamp());
      have_last = true;
      const auto t0 = std::chrono::steady_clock::now();
      if (pm.steps().empty()) {
        std::fprintf(stderr, "trajectory: the plan has no steps (%s)\n", pm.status().c_str());
        if (once) return finish(3, "no plan: " + pm.status());
        continue;
      }
      terrain_io::Terrain t = FromMsg(tm);
      if (plan_shrink > 0) t = terrain_io::ShrinkTerrain(t, plan_shrink);
      const spot_kinematics::Terrain kt = spot_kinematics::FromTerrainIo(t);  // with its centreline
      const spot_kinematics::PairPlan pair = ToPairPlan(pm);
      const spot_kinematics::GaitResult gait = spot_kinematics::BuildGait(model, pair, kt, po.gait);
      if (!out_dir.empty()) {
        std::filesystem::create_directories(out_dir);
        spot_io::WriteFilesAtomically(
            {{(std::filesystem::path(out_dir) / "gait.json").string(), spot_kinematics::GaitToJson(model, gait) + "\n"},
             {(std::filesystem::path(out_dir) / "gait.svg").string(), spot_kinematics::GaitToSvg(model, gait, kt)}});
      }
      report.extra()["gait"] = {{"stances", gait.stances.size()},
                                {"message", gait.is_success() ? nlohmann::json(nullptr) : nlohmann::json(gait.message)}};
      if (!gait.is_success()) {
        std::fprintf(stderr, "trajectory: gait cannot be built: %s\n", gait.message.c_str());
        if (once) return finish(3, "gait cannot be built: " + gait.message);
        continue;
      }
      spot_control::GaitTrajectoryStats stats;
      const spot_control::JointTrajectory traj =
          spot_control::TrajectoryFromGait(model, gait.stances, po.gait_trajectory, &stats);
      traj.validate();
      spot_gcs_msgs::msg::ReferenceTrajectory rm = ToMsg(traj, model);
      rm.header().stamp(pm.header().stamp());
      trajectory_msgs::msg::JointTrajectory jt = ToJointTrajectory(traj, model);
      ref_out.write(rm);
      jt_out.write(jt);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      report.extra()["trajectory"] = {{"tracker", "gait"}, {"duration", traj.end_time() - traj.start_time()},
                                      {"knots", traj.size()}, {"ms", ms}};
      std::fprintf(stderr, "trajectory: %zu stances, reference %.2f s, %zu knots (%.0f ms)\n",
                   gait.stances.size(), traj.end_time() - traj.start_time(), traj.size(), ms);
      if (once) return finish(0, "");
    }
    return finish(0, "");
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}
