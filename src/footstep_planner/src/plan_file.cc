#include "footstep_planner/plan_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "spot_io/file.h"
#include "spot_io/text.h"

namespace footstep_planner {
namespace {

using nlohmann::json;

json Point(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string PlanToJson(const FootstepPlan& plan, const terrain_io::Terrain& terrain,
                       const PlannerOptions& o) {
  json j;
  j["status"] = gcs::ToString(plan.status);
  j["cost"] = Num(plan.cost);
  j["lower_bound"] = Num(plan.lower_bound);
  j["gap"] = Num(plan.gap);
  json steps = json::array();
  for (const auto& s : plan.steps) {
    json st;
    st["left"] = Point(s.left);
    st["right"] = Point(s.right);
    st["left_stone"] = s.left_stone >= 0 ? json(terrain.stones[s.left_stone].name()) : json(nullptr);
    st["right_stone"] = s.right_stone >= 0 ? json(terrain.stones[s.right_stone].name()) : json(nullptr);
    st["moved"] = s.moved == Moved::kNone ? json(nullptr) : json(ToString(s.moved));
    // Heights of the feet (2.5-D terrains): the z of each foot's stone.
    if (s.left_stone >= 0) st["left_z"] = terrain.stones[s.left_stone].z();
    if (s.right_stone >= 0) st["right_z"] = terrain.stones[s.right_stone].z();
    steps.push_back(st);
  }
  j["steps"] = steps;
  const auto& g = plan.gcs_stats;
  j["stats"] = {{"vertices", g.vertices},
                {"edges", g.edges},
                {"edges_used", g.edges_used},
                {"lp_rows", g.lp_rows},
                {"lp_cols", g.lp_cols},
                {"build_ms", g.build_ms},
                {"graph_build_ms", plan.graph_stats.build_ms},
                {"foot_reach_ms", plan.foot_reach_ms},
                {"precheck_ms", plan.graph_stats.precheck_ms},
                {"preprocessing_ms", g.preprocessing_ms},
                {"search_ms", g.search_ms},
                {"search_checks", g.search_checks},
                {"search_settled", g.search_settled},
                {"edges_pruned", g.edges_pruned},
                {"relaxation_ms", g.relaxation_ms},
                {"rounding_ms", g.rounding_ms},
                {"restriction_ms", g.restriction_ms},
                {"total_ms", g.total_ms},
                {"paths_tried", g.paths_tried},
                {"paths_distinct", g.paths_distinct},
                {"paths_feasible", g.paths_feasible},
                {"restrictions_solved", g.restrictions_solved},
                {"redundant_rows", g.redundant_rows},
                {"lazy_cuts", g.lazy_cuts},
                {"cut_rounds", g.cut_rounds},
                {"mip_nodes", g.mip_nodes}};
  j["options"] = {{"step", o.step},
                  {"sprawl_x", o.sprawl_x},
                  {"sprawl_y", o.sprawl_y},
                  {"lr_margin", o.lr_margin ? json(*o.lr_margin) : json(nullptr)},
                  {"heading", ToString(o.heading)},
                  {"cost", ToString(o.cost)},
                  {"max_visits", o.max_visits},
                  {"max_step_up", o.max_step_up},
                  {"foot_margin", o.foot_margin},
                  {"min_separation", o.min_separation},
                  {"mode", o.solve.mode == gcs::SolveMode::kExact ? "exact" : "relax"}};
  return j.dump(2) + "\n";
}

std::string PlanToSvg(const FootstepPlan& plan, const terrain_io::Terrain& terrain) {
  auto box = terrain.BoundingBox();
  for (const auto& p : terrain.goal) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  const double margin = 0.2, scale = 400.0;  // pixels per metre
  const Eigen::Vector2d lo = box.min.array() - margin, hi = box.max.array() + margin;
  const double W = (hi.x() - lo.x()) * scale, H = (hi.y() - lo.y()) * scale;
  auto X = [&](double x) { return (x - lo.x()) * scale; };
  auto Y = [&](double y) { return (hi.y() - y) * scale; };  // y up
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto poly = [&](const std::vector<Eigen::Vector2d>& pts, const char* fill, const char* stroke) {
    s << "<polygon points=\"";
    for (const auto& p : pts) s << X(p.x()) << "," << Y(p.y()) << " ";
    s << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"1.5\"/>\n";
  };
  poly(terrain.goal, "#c8f0c8", "#2a8a2a");
  for (const auto& st : terrain.stones) {
    poly(st.vertices(), "#d9d4cc", "#7a7060");
    const Eigen::Vector2d c = st.Centroid();
    s << "<text x=\"" << X(c.x()) << "\" y=\"" << Y(c.y()) << "\" font-size=\"10\" fill=\"#7a7060\" text-anchor=\"middle\">"
      << spot_io::EscapeXml(st.name()) << "</text>\n";
  }
  const double start_r = 0.06 * scale;
  for (const auto& p : {terrain.start.left, terrain.start.right})
    s << "<rect x=\"" << X(p.x()) - start_r << "\" y=\"" << Y(p.y()) - start_r << "\" width=\"" << 2 * start_r
      << "\" height=\"" << 2 * start_r << "\" fill=\"none\" stroke=\"#2050c0\" stroke-width=\"2\"/>\n";
  // Foot tracks, then numbered feet.
  for (int foot = 0; foot < 2; ++foot) {
    s << "<polyline fill=\"none\" stroke=\"" << (foot == 0 ? "#d03030" : "#3050d0")
      << "\" stroke-dasharray=\"4,3\" stroke-width=\"1.5\" points=\"";
    for (const auto& st : plan.steps) {
      const Eigen::Vector2d& p = foot == 0 ? st.left : st.right;
      s << X(p.x()) << "," << Y(p.y()) << " ";
    }
    s << "\"/>\n";
  }
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const Stance& st = plan.steps[i];
    for (int foot = 0; foot < 2; ++foot) {
      if (i > 0 && ((foot == 0) != (st.moved == Moved::kLeft))) continue;  // only the foot that moved
      const Eigen::Vector2d& p = foot == 0 ? st.left : st.right;
      s << "<circle cx=\"" << X(p.x()) << "\" cy=\"" << Y(p.y()) << "\" r=\"9\" fill=\""
        << (foot == 0 ? "#d03030" : "#3050d0") << "\"/>\n";
      s << "<text x=\"" << X(p.x()) << "\" y=\"" << Y(p.y()) + 3.5 << "\" font-size=\"10\" fill=\"white\" text-anchor=\"middle\">"
        << i << "</text>\n";
    }
  }
  s << "<text x=\"8\" y=\"16\" font-size=\"13\">" << gcs::ToString(plan.status) << ": " << plan.steps.size() - 1
    << " steps, cost " << plan.cost << ", bound " << plan.lower_bound << " (left red, right blue)</text>\n";
  s << "</svg>\n";
  return s.str();
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  spot_io::WriteFileAtomically(path, text);
}

}  // namespace footstep_planner
