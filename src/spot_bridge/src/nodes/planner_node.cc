// spot_planner_node: /terrain -> GCS footstep plan -> the latched /footstep_plan
// (spot_gcs_msgs/FootstepPlan) and /plan/front_left_path, /plan/front_right_path (nav_msgs/Path);
// plans again on every new terrain. The planner options are spot_pipeline's (its recommended
// limits, then the robot envelope if they find no plan, the lr margin and sprawl along the
// terrain's centreline if it has one, the stones shrunk by --plan-shrink). With --out DIR it writes DIR/plan.json and
// DIR/plan.svg as spot_pipeline does.
//   spot_planner_node [--out DIR] [--plan-shrink 0.03] [--once] [--domain N] [--transport ..]
// Exit 0 when stopped (or after the first plan with --once), 3 no plan (with --once), 4 no
// terrain within --wait-timeout, 2 bad option, 1 internal error.
#include <filesystem>
#include <optional>
#include <thread>

#include <footstep_planner/plan_file.h>
#include <footstep_planner/plan_validator.h>
#include <footstep_planner/planner.h>
#include <nav_msgs/msg/PathPubSubTypes.h>
#include <spot_gcs_msgs/msg/FootstepPlanPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_io/file.h>
#include <spot_pipeline/pipeline.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

int main(int argc, char** argv) {
  CLI::App app{"spot_planner_node: /terrain -> /footstep_plan (GCS footstep planner)"};
  NodeCommon c;
  std::string out_dir;
  double plan_shrink = spot_pipeline::PipelineOptions{}.plan_shrink;
  bool once = false;
  AddCommonOptions(app, c);
  app.add_option("--out", out_dir, "write plan.json and plan.svg into this folder");
  app.add_option("--plan-shrink", plan_shrink, "m, plan on the stones shrunk by this, [0, 0.2]")
      ->check(FiniteRange(0.0, 0.2))->capture_default_str();
  app.add_flag("--once", once, "exit after the first plan");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  InstallStopHandlers();
  NodeReport report("planner", c.report);
  try {
    const footstep_planner::PlannerOptions po = spot_pipeline::RecommendedPlannerOptions();
    const std::optional<footstep_planner::PlannerOptions> envelope = spot_pipeline::PipelineOptions{}.planner_envelope;
    Participant p(MakeParticipantOptions(c, "planner"));
    Reader<spot_gcs_msgs::msg::SteppingStonesPubSubType> terrain_in(p, "/terrain", Qos::kLatched);
    Writer<spot_gcs_msgs::msg::FootstepPlanPubSubType> plan_out(p, "/footstep_plan", Qos::kLatched);
    Writer<nav_msgs::msg::PathPubSubType> left_out(p, "/plan/front_left_path", Qos::kLatched);
    Writer<nav_msgs::msg::PathPubSubType> right_out(p, "/plan/front_right_path", Qos::kLatched);
    auto finish = [&](int code, const std::string& msg) {
      report.add(terrain_in.stats());
      report.add(plan_out.stats());
      report.add(left_out.stats());
      report.add(right_out.stats());
      return report.finish(code, msg);
    };
    spot_gcs_msgs::msg::SteppingStones tm;
    if (!WaitFor(terrain_in, tm, c.wait_timeout)) {
      return g_stop ? finish(0, "") : finish(4, "no /terrain within " + std::to_string(c.wait_timeout) + " s");
    }
    int plans = 0;
    int last_code = 0;
    for (;;) {
      const auto t0 = std::chrono::steady_clock::now();
      terrain_io::Terrain plan_terrain;
      try {
        const terrain_io::Terrain t = FromMsg(tm);
        plan_terrain = plan_shrink > 0 ? terrain_io::ShrinkTerrain(t, plan_shrink) : t;
      } catch (const std::exception& e) {
        if (once) return finish(2, std::string("bad /terrain: ") + e.what());
        std::fprintf(stderr, "planner: bad /terrain ignored: %s\n", e.what());
      }
      if (!plan_terrain.stones.empty()) {
        // A course that turns (the terrain's centreline): the lr margin and sprawl follow it,
        // as in spot_pipeline.
        footstep_planner::PlannerOptions course_po = po;
        if (course_po.course.empty()) course_po.course = plan_terrain.centerline;
        footstep_planner::FootstepPlan plan = footstep_planner::PlanFootsteps(plan_terrain, course_po);
        if (!plan.is_success() && envelope) {
          // spot_pipeline's PipelineOptions::planner_envelope: the robot's whole envelope when
          // the preferred limits find no plan (every turning course measured needed it).
          course_po = *envelope;
          if (course_po.course.empty()) course_po.course = plan_terrain.centerline;
          plan = footstep_planner::PlanFootsteps(plan_terrain, course_po);
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        spot_gcs_msgs::msg::FootstepPlan pm = ToMsg(plan, plan_terrain);
        std::vector<std::string> violations;
        if (plan.is_success()) violations = footstep_planner::ValidatePlan(plan_terrain, plan, course_po);
        if (!violations.empty()) {
          pm.status("invalid");
          pm.steps().clear();
        }
        plan_out.write(pm);
        if (plan.is_success() && violations.empty()) {
          nav_msgs::msg::Path l = FrontFootPath(pm, true), r = FrontFootPath(pm, false);
          left_out.write(l);
          right_out.write(r);
        }
        ++plans;
        report.extra()["plan"] = {{"status", gcs::ToString(plan.status)},
                                  {"steps", plan.is_success() ? static_cast<int>(plan.steps.size()) - 1 : 0},
                                  {"cost", plan.cost}, {"lower_bound", plan.lower_bound},
                                  {"gap", plan.gap}, {"violations", violations}, {"ms", ms},
                                  {"plans", plans}};
        std::fprintf(stderr, "planner: plan %d: %s, %zu steps, cost %g, gap %g (%.0f ms)\n", plans,
                     gcs::ToString(plan.status), plan.steps.size(), plan.cost, plan.gap, ms);
        if (!out_dir.empty() && plan.is_success()) {
          std::filesystem::create_directories(out_dir);
          spot_io::WriteFilesAtomically(
              {{(std::filesystem::path(out_dir) / "plan.json").string(),
                footstep_planner::PlanToJson(plan, plan_terrain, course_po)},
               {(std::filesystem::path(out_dir) / "plan.svg").string(),
                footstep_planner::PlanToSvg(plan, plan_terrain)}});
        }
        last_code = plan.is_success() && violations.empty() ? 0 : 3;
        if (once) return finish(last_code, last_code == 0 ? "" : "no valid plan: " + std::string(gcs::ToString(plan.status)));
      }
      // Re-plan on a new terrain; end on SIGINT/SIGTERM.
      bool got = false;
      while (!g_stop.load() && !(got = terrain_in.take(tm, std::chrono::milliseconds(50)))) {
      }
      if (!got) break;
    }
    return finish(0, "");
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}
