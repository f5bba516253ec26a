// footstep_plan: plan the two front feet of Spot across stepping stones (GCS).
// Exit codes: 0 plan found, 1 internal error, 2 bad input (options out of range, a bad terrain, an
// --out/--svg that cannot be written: checked before the work starts), 3 no plan exists, 4 time
// limit. plan.json and plan.svg are written as a unit: both or neither.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "footstep_planner/cli_options.h"
#include "footstep_planner/plan_file.h"
#include "spot_io/file.h"
#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "terrain_io/terrain_file.h"
#include "terrain_io/terrain_generator.h"

namespace fp = footstep_planner;

namespace {
constexpr int kOk = 0, kInternal = 1, kBadInput = 2, kNoPlan = 3, kTimeLimit = 4;
constexpr int kDefaultMaxStones = 2000;
}

int main(int argc, char** argv) {
  CLI::App app{"Plan footsteps for the two front feet across stepping stones (graph of convex sets)."};
  std::string terrain_path, out_path, svg_path, cost = "steps", mode = "relax";
  fp::PlannerOptions o;
  fp::PlannerCliOptions planner_cli;
  bool preprocess = false, verbose = false, no_cycle_cuts = false;
  int rounded = o.solve.max_rounded_paths, trials = o.solve.max_rounding_trials;
  std::uint64_t seed = 0;
  app.add_option("--terrain", terrain_path, "terrain JSON file (default: the built-in default terrain)");
  app.add_option("--out", out_path, "plan JSON file to write")->required();
  app.add_option("--svg", svg_path, "SVG picture of the plan to write");
  fp::AddPlannerCliOptions(app, o, planner_cli);
  app.add_option("--cost", cost, "steps or steps+sq")->capture_default_str();
  app.add_option("--sq-weight", o.sq_weight, "weight w of steps+sq")->capture_default_str();
  app.add_option("--max-visits", o.max_visits, "uses allowed per stone pair (vertex copies)")->capture_default_str();
  app.add_option("--min-separation", o.min_separation, "min distance between the feet (non-convex, restriction only)");
  app.add_option("--foot-margin", o.foot_margin, "steps cost: footholds up to this far inside their stones [m]")->capture_default_str();
  app.add_option("--max-step-up", o.max_step_up, "2.5-D: max height difference between the feet's stones and per step [m]")->capture_default_str();
  app.add_option("--max-search-checks", o.solve.max_search_checks, "path search budget in prefix LPs (0: relaxation + rounding only)")->capture_default_str();
  app.add_option("--mode", mode, "relax or exact")->capture_default_str();
  app.add_option("--max-rounded-paths", rounded, "distinct rounded paths")->capture_default_str();
  app.add_option("--max-rounding-trials", trials, "rounding trials")->capture_default_str();
  app.add_option("--seed", seed, "rounding seed (>= 0)")->capture_default_str()->check(CLI::NonNegativeNumber);
  int max_stones = kDefaultMaxStones;
  app.add_option("--max-stones", max_stones,
                 "refuse terrains of more stones, in [1, 1000000] (the graph of a 1000-stone field "
                 "takes about 1 GB and more than a minute)")
      ->capture_default_str();
  app.add_flag("--preprocess", preprocess, "remove edges no s-t path can use first");
  app.add_flag("--no-two-cycle-cuts", no_cycle_cuts, "leave the two-cycle cuts out of the relaxation");
  bool cbc_only = false;
  app.add_flag("--cbc-only", cbc_only, "with --mode exact: Cbc alone, no path search and no relaxation + rounding first (the plain MICP, for comparisons)");
  bool no_precheck = false, no_foot_reach = false, no_reach_boxes = false;
  app.add_flag("--no-precheck", no_precheck, "no stone-pair reachability pre-check before the graph");
  app.add_flag("--no-foot-reach", no_foot_reach, "no per-foot step bounds (pre-check and the search's cost-to-go)");
  app.add_flag("--no-reach-boxes", no_reach_boxes, "no reachability boxes in the path search");
  app.add_flag("-v,--verbose", verbose, "print solver progress");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    const std::string planner_error = fp::ApplyPlannerCliOptions(planner_cli, &o);
    if (!planner_error.empty()) throw std::invalid_argument(planner_error);
    const auto c = fp::ParseCostKind(cost);
    if (!c) { std::cerr << "error: --cost must be steps or steps+sq, got \"" << cost << "\"\n"; return kBadInput; }
    if (mode != "relax" && mode != "exact") { std::cerr << "error: --mode must be relax or exact, got \"" << mode << "\"\n"; return kBadInput; }
    o.cost = *c;
    o.solve.mode = mode == "exact" ? gcs::SolveMode::kExact : gcs::SolveMode::kRelaxation;
    o.solve.max_rounded_paths = rounded;
    o.solve.max_rounding_trials = trials;
    o.solve.rounding_seed = seed;
    o.solve.preprocessing = preprocess;
    o.solve.two_cycle_cuts = !no_cycle_cuts;
    if (cbc_only) {
      if (mode != "exact") { std::cerr << "error: --cbc-only needs --mode exact\n"; return kBadInput; }
      o.solve.exact_warm_start = false;
      o.solve.max_search_checks = 0;
      o.reachability_precheck = false;  // none of the planner's own proofs
      o.foot_reach_bound = false;
    }
    if (no_precheck) o.reachability_precheck = false;
    if (no_foot_reach) o.foot_reach_bound = false;
    if (no_reach_boxes) o.solve.reach_heuristic = false;
    o.solve.verbose = verbose;
    fp::CheckPlannerOptions(o);
    if (max_stones < 1 || max_stones > 1000000) {
      throw std::invalid_argument("--max-stones must be in [1, 1000000], got " +
                                  std::to_string(max_stones));
    }
    std::vector<spot_io::FileArg> outputs{{"--out", out_path}};
    if (app.count("--svg") > 0) outputs.push_back({"--svg", svg_path});
    spot_io::CheckOutputs(outputs, {{"--terrain", terrain_path}});
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const spot_io::IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  }

  terrain_io::Terrain terrain;
  try {
    if (terrain_path.empty()) {
      std::cerr << "footstep_plan: no --terrain given, using the built-in default terrain\n";
      terrain = terrain_io::DefaultTerrain();
    } else {
      terrain = terrain_io::LoadTerrainFile(terrain_path);
    }
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  }
  if (terrain.stones.size() > static_cast<std::size_t>(max_stones)) {
    std::cerr << "error: " << (terrain_path.empty() ? "the default terrain" : terrain_path) << ": "
              << terrain.stones.size() << " stones, more than --max-stones " << max_stones
              << " (the footstep graph grows too large to build in reasonable time and memory)\n";
    return kBadInput;
  }

  // A terrain with a centreline (a course that turns): the lr margin follows the course.
  if (!terrain.centerline.empty()) {
    o.course = terrain.centerline;
    if (o.lr_margin) std::cerr << "footstep_plan: the lr margin follows the terrain's centreline\n";
  }
  try {
    std::cerr << "footstep_plan: " << terrain.stones.size() << " stones; building the graph and solving ("
              << mode << ")...\n";
    const fp::FootstepPlan plan = fp::PlanFootsteps(terrain, o);
    const auto& s = plan.gcs_stats;
    std::fprintf(stderr, "footstep_plan: graph %d vertices, %d edges (built in %.1f ms from %d stone pairs, "
                 "%d candidate steps, %d needing an LP)%s\n",
                 s.vertices, s.edges, plan.graph_stats.build_ms, plan.graph_stats.pairs_explored,
                 plan.graph_stats.candidates, plan.graph_stats.candidates_lp,
                 s.lp_rows > 0 ? ("; relaxation LP " + std::to_string(s.lp_rows) + " x " + std::to_string(s.lp_cols)).c_str() : "");
    if (!plan.is_success()) {
      std::cerr << "footstep_plan: no plan: " << plan.message << "\n";
      return plan.status == gcs::SolveStatus::kInfeasible ? kNoPlan
             : plan.status == gcs::SolveStatus::kTimeLimit ? kTimeLimit : kInternal;
    }
    const auto violations = fp::ValidatePlan(terrain, plan, o);
    if (!violations.empty()) {
      std::cerr << "footstep_plan: internal error: the plan fails validation:\n";
      for (const auto& v : violations) std::cerr << "  " << v << "\n";
      return kInternal;
    }
    const std::string plan_json = fp::PlanToJson(plan, terrain, o);
    const std::string plan_svg = svg_path.empty() ? "" : fp::PlanToSvg(plan, terrain);
    std::vector<spot_io::FileContents> files{{out_path, plan_json}};
    if (!svg_path.empty()) files.push_back({svg_path, plan_svg});
    spot_io::WriteFilesAtomically(files);
    std::printf("%s: %zu steps, cost %.6g, lower bound %.6g, gap %.3g%%; %d vertices, %d edges; "
                "graph %.1f ms, path search %.1f ms (%d prefix LPs%s), ",
                gcs::ToString(plan.status), plan.steps.size() - 1, plan.cost, plan.lower_bound, 100 * plan.gap,
                s.vertices, s.edges, plan.graph_stats.build_ms, s.search_ms, s.search_checks,
                s.search_settled ? ", certified alone" : "");
    if (s.search_settled)
      std::printf("no relaxation needed, total %.1f ms\n", s.total_ms);
    else
      std::printf("%d edges pruned, relaxation %.1f ms, rounding %.1f ms (%d trials, %d distinct paths), "
                  "restriction %.1f ms, total %.1f ms\n",
                  s.edges_pruned, s.relaxation_ms, s.rounding_ms, s.paths_tried, s.paths_distinct,
                  s.restriction_ms, s.total_ms);
    std::printf("wrote %s%s%s\n", out_path.c_str(), svg_path.empty() ? "" : " and ", svg_path.c_str());
    return kOk;
  } catch (const spot_io::IoError& e) {
    std::cerr << "error: cannot write the output: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kInternal;
  }
}
