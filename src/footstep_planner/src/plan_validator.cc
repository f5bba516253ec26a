#include "footstep_planner/plan_validator.h"

#include <cmath>
#include <sstream>

namespace footstep_planner {
namespace {

bool InConvexPolygon(const std::vector<Eigen::Vector2d>& ccw, const Eigen::Vector2d& p, double tol) {
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Eigen::Vector2d a = ccw[i], b = ccw[(i + 1) % ccw.size()];
    const Eigen::Vector2d e = b - a;
    const double cross = e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x());
    if (cross / e.norm() < -tol) return false;  // right of a CCW edge: outside
  }
  return true;
}

}  // namespace

std::vector<std::string> ValidatePlan(const terrain_io::Terrain& terrain, const FootstepPlan& plan,
                                      const PlannerOptions& o, double tol) {
  std::vector<std::string> bad;
  auto fail = [&](size_t i, const std::string& what) {
    std::ostringstream s;
    s << "steps[" << i << "]: " << what;
    bad.push_back(s.str());
  };
  if (plan.steps.empty()) {
    bad.push_back("the plan has no steps");
    return bad;
  }
  const auto& s0 = plan.steps[0];
  if ((s0.left - terrain.start.left).norm() > tol || (s0.right - terrain.start.right).norm() > tol)
    fail(0, "is not the start stance");
  if (s0.moved != Moved::kNone) fail(0, "the start must have moved = null");
  const int n_stones = static_cast<int>(terrain.stones.size());
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const Stance& s = plan.steps[i];
    for (auto [p, idx, foot] : {std::tuple{s.left, s.left_stone, "left"}, {s.right, s.right_stone, "right"}}) {
      if (idx < 0 || idx >= n_stones) {
        fail(i, std::string(foot) + " foot has no stone");
        continue;
      }
      if (!InConvexPolygon(terrain.stones[idx].vertices(), p, tol))
        fail(i, std::string(foot) + " foot is outside its stone " + terrain.stones[idx].name());
    }
    if (i == 0) continue;
    const Stance& prev = plan.steps[i - 1];
    const bool left_moved = (s.left - prev.left).cwiseAbs().maxCoeff() > tol;
    const bool right_moved = (s.right - prev.right).cwiseAbs().maxCoeff() > tol;
    if (s.moved == Moved::kNone) fail(i, "moved is null after the start");
    if (s.moved == Moved::kLeft && right_moved) fail(i, "the right (stance) foot moved during a left step");
    if (s.moved == Moved::kRight && left_moved) fail(i, "the left (stance) foot moved during a right step");
    const bool is_left = s.moved == Moved::kLeft;
    const Eigen::Vector2d d = is_left ? Eigen::Vector2d(s.left - prev.left) : Eigen::Vector2d(s.right - prev.right);
    if (std::abs(d.x()) > o.step + tol || std::abs(d.y()) > o.step + tol)
      fail(i, "the swing foot moved more than step " + std::to_string(o.step));
    const int from = is_left ? prev.left_stone : prev.right_stone;
    const int to = is_left ? s.left_stone : s.right_stone;
    if (o.max_visits <= 1 && from == to) fail(i, "the swing foot landed on the stone it left");
    if ((is_left ? s.right_stone != prev.right_stone : s.left_stone != prev.left_stone))
      fail(i, "the stance foot changed stone");
    const Eigen::Vector2d lr = s.left - s.right;
    // The heading's left normal at this stance (fixed, or the course's at its stones).
    Eigen::Vector2d n = StanceLeftNormal(o, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    bool has_heading = true;
    if (!o.course.empty()) {
      if (s.left_stone < 0 || s.right_stone < 0) {
        fail(i, "a stance off the stones has no course heading");
        has_heading = false;
      } else {
        n = StanceLeftNormal(o, terrain.stones[s.left_stone].Centroid(), terrain.stones[s.right_stone].Centroid());
      }
    }
    if (o.course.empty()) {
      if (std::abs(lr.x()) > o.sprawl_x + tol) fail(i, "|x_left - x_right| exceeds sprawl_x");
      if (std::abs(lr.y()) > o.sprawl_y + tol) fail(i, "|y_left - y_right| exceeds sprawl_y");
    } else if (has_heading) {
      // The sprawl box turned to the course (PlannerOptions::course).
      const Eigen::Vector2d t(n.y(), -n.x());
      if (std::abs(t.dot(lr)) > o.sprawl_x + tol) fail(i, "the feet's distance along the course exceeds sprawl_x");
      if (std::abs(n.dot(lr)) > o.sprawl_y + tol) fail(i, "the feet's distance across the course exceeds sprawl_y");
    }
    if (o.lr_margin && has_heading) {
      if (n.dot(lr) < *o.lr_margin - tol) fail(i, "the left-right margin is violated");
    }
    if (s.left_stone >= 0 && s.right_stone >= 0 &&
        std::abs(terrain.stones[s.left_stone].z() - terrain.stones[s.right_stone].z()) > o.max_step_up + tol)
      fail(i, "the feet's stones differ in height by more than max_step_up");
    if (from >= 0 && to >= 0 && std::abs(terrain.stones[from].z() - terrain.stones[to].z()) > o.max_step_up + tol)
      fail(i, "the swing foot stepped up or down more than max_step_up");
    if (o.min_separation > 0 && lr.norm() < o.min_separation - tol)
      fail(i, "the feet are closer than min_separation");
  }
  const Stance& last = plan.steps.back();
  if (!InConvexPolygon(terrain.goal, last.left, tol) || !InConvexPolygon(terrain.goal, last.right, tol))
    bad.push_back("the last stance is not inside the goal");
  if (o.cost == CostKind::kSteps &&
      std::abs(plan.cost - static_cast<double>(plan.steps.size() - 1)) > 1e-6)
    bad.push_back("the cost " + std::to_string(plan.cost) + " is not the number of steps " +
                  std::to_string(plan.steps.size() - 1));
  return bad;
}

}  // namespace footstep_planner
