#include "footstep_planner/planner_options.h"

#include <cmath>
#include <stdexcept>

#include "footstep_planner/footstep_plan.h"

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

void CheckPlannerOptions(const PlannerOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(std::string("option ") + name + " must be a finite number > 0, got " + std::to_string(v));
  };
  positive(o.step, "step");
  positive(o.sprawl_x, "sprawl_x");
  positive(o.sprawl_y, "sprawl_y");
  if (o.lr_margin && !std::isfinite(*o.lr_margin))
    throw std::invalid_argument("option lr_margin must be finite");
  if (!std::isfinite(o.sq_weight) || o.sq_weight < 0)
    throw std::invalid_argument("option sq_weight must be finite and >= 0");
  if (o.max_visits < 1 || o.max_visits > 16)
    throw std::invalid_argument("option max_visits must be in [1, 16], got " + std::to_string(o.max_visits));
  if (!std::isfinite(o.min_separation) || o.min_separation < 0)
    throw std::invalid_argument("option min_separation must be finite and >= 0");
  if (!std::isfinite(o.foot_margin) || o.foot_margin < 0)
    throw std::invalid_argument("option foot_margin must be finite and >= 0");
  if (!std::isfinite(o.max_step_up) || o.max_step_up < 0)
    throw std::invalid_argument("option max_step_up must be finite and >= 0");
  if (o.solve.max_search_checks < 0) throw std::invalid_argument("option max_search_checks must be >= 0");
  if (o.solve.max_rounded_paths < 1) throw std::invalid_argument("option max_rounded_paths must be >= 1");
  if (o.solve.max_rounding_trials < 1) throw std::invalid_argument("option max_rounding_trials must be >= 1");
  if (!(o.solve.time_limit > 0)) throw std::invalid_argument("option time_limit must be > 0");
}

}  // namespace footstep_planner
