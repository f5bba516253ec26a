#include "footstep_planner/planner_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <stdexcept>

#include "footstep_planner/footstep_plan.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

std::optional<Heading> ParseHeading(const std::string& text) {
  if (text == "+x") return Heading::kPlusX;
  if (text == "-x") return Heading::kMinusX;
  if (text == "+y") return Heading::kPlusY;
  if (text == "-y") return Heading::kMinusY;
  return std::nullopt;
}

const char* ToString(Heading h) {
  switch (h) {
    case Heading::kPlusX: return "+x";
    case Heading::kMinusX: return "-x";
    case Heading::kPlusY: return "+y";
    case Heading::kMinusY: return "-y";
  }
  return "?";
}

std::optional<CostKind> ParseCostKind(const std::string& text) {
  if (text == "steps") return CostKind::kSteps;
  if (text == "steps+sq") return CostKind::kStepsPlusSquared;
  return std::nullopt;
}

const char* ToString(CostKind k) { return k == CostKind::kSteps ? "steps" : "steps+sq"; }

const char* ToString(Moved m) {
  switch (m) {
    case Moved::kNone: return "none";
    case Moved::kLeft: return "left";
    case Moved::kRight: return "right";
  }
  return "?";
}

namespace {

// "option sprawl_x (--sprawl-x)": the field and the footstep_plan / spot_pipeline flag.
std::string OptionName(const char* field) {
  std::string flag = field;
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return std::string("option ") + field + " (--" + flag + ")";
}

std::string Format(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

// v in [lo, hi] (lo excluded if open_low), finite.
void InRange(double v, double lo, double hi, bool open_low, const char* field, const char* unit) {
  if (std::isfinite(v) && (open_low ? v > lo : v >= lo) && v <= hi) return;
  throw std::invalid_argument(OptionName(field) + " must be in " + (open_low ? "(" : "[") +
                              Format(lo) + ", " + Format(hi) + "]" + unit + ", got " + Format(v));
}

}  // namespace

Eigen::Vector2d CourseLeftNormal(const std::vector<Eigen::Vector2d>& course, const Eigen::Vector2d& p) {
  if (course.size() < 2) throw std::invalid_argument("CourseLeftNormal: the course needs at least 2 points");
  const Eigen::Vector2d dir = terrain_io::CenterlineDirection(course, p);
  return {-dir.y(), dir.x()};
}

Eigen::Vector2d StanceLeftNormal(const PlannerOptions& o, const Eigen::Vector2d& left_centroid,
                                 const Eigen::Vector2d& right_centroid) {
  if (!o.course.empty()) return CourseLeftNormal(o.course, 0.5 * (left_centroid + right_centroid));
  switch (o.heading) {
    case Heading::kPlusX: return {0, 1};
    case Heading::kMinusX: return {0, -1};
    case Heading::kPlusY: return {-1, 0};
    case Heading::kMinusY: return {1, 0};
  }
  return {0, 1};
}

Eigen::Vector2d SprawlExtents(const PlannerOptions& o, const Eigen::Vector2d& n) {
  if (o.course.empty()) return {o.sprawl_x, o.sprawl_y};
  const Eigen::Vector2d t(n.y(), -n.x());
  return {std::abs(t.x()) * o.sprawl_x + std::abs(n.x()) * o.sprawl_y,
          std::abs(t.y()) * o.sprawl_x + std::abs(n.y()) * o.sprawl_y};
}

void CheckPlannerOptions(const PlannerOptions& o) {
  InRange(o.step, 0, kMaxPlannerLength, true, "step", " m");
  InRange(o.sprawl_x, 0, kMaxPlannerLength, true, "sprawl_x", " m");
  InRange(o.sprawl_y, 0, kMaxPlannerLength, true, "sprawl_y", " m");
  if (o.lr_margin) InRange(*o.lr_margin, -kMaxPlannerLength, kMaxPlannerLength, false, "lr_margin", " m");
  InRange(o.sq_weight, 0, 1e6, false, "sq_weight", "");
  InRange(o.max_visits, 1, 16, false, "max_visits", "");
  InRange(o.min_separation, 0, kMaxPlannerLength, false, "min_separation", " m");
  InRange(o.foot_margin, 0, kMaxPlannerLength, false, "foot_margin", " m");
  InRange(o.max_step_up, 0, kMaxPlannerLength, false, "max_step_up", " m");
  InRange(o.solve.max_search_checks, 0, 1e7, false, "max_search_checks", "");
  InRange(o.solve.max_rounded_paths, 1, 1e5, false, "max_rounded_paths", "");
  InRange(o.solve.max_rounding_trials, 1, 1e6, false, "max_rounding_trials", "");
  if (!o.course.empty()) {
    if (o.course.size() < 2) throw std::invalid_argument("option course must have at least 2 points");
    for (size_t i = 0; i < o.course.size(); ++i) {
      if (!o.course[i].allFinite() || o.course[i].cwiseAbs().maxCoeff() > 1e4)
        throw std::invalid_argument("option course: point " + std::to_string(i) + " is not finite or beyond 10^4 m");
      if (i > 0 && (o.course[i] - o.course[i - 1]).norm() < 1e-9)
        throw std::invalid_argument("option course: points " + std::to_string(i - 1) + " and " +
                                    std::to_string(i) + " coincide");
    }
  }
  // The default, infinity, is "no limit"; a given limit is finite.
  if (o.solve.time_limit != std::numeric_limits<double>::infinity()) {
    InRange(o.solve.time_limit, 0, kMaxPlannerTimeLimit, true, "time_limit", " s");
  }
}

}  // namespace footstep_planner
