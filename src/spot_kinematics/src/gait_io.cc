#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "spot_io/file.h"
#include "spot_io/json.h"
#include "spot_io/text.h"
#include "spot_kinematics/gait.h"
#include "terrain_io/terrain_file.h"

namespace spot_kinematics {
namespace {

using nlohmann::json;

json parseJson(const std::string& text, const char* what) {
  try {
    return spot_io::ParseJson(text, what);
  } catch (const spot_io::IoError& e) {
    throw InputError(e.what());
  }
}

const json& field(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) {
    throw InputError(where + ": missing field \"" + key + "\"");
  }
  return obj.at(key);
}

double number(const json& v, const std::string& where) {
  if (!v.is_number()) throw InputError(where + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(where + ": not finite");
  return d;
}

Eigen::Vector2d point2(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2) {
    throw InputError(where + ": expected [x, y], got " + spot_io::Printable(v.dump(), 60));
  }
  return {number(v[0], where), number(v[1], where)};
}

std::string str(const json& v, const std::string& where) {
  if (!v.is_string()) throw InputError(where + ": expected a string");
  return v.get<std::string>();
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec(const Vector12d& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}
json pose(const BodyPose& p) { return {{"xyz", vec(p.xyz)}, {"yaw", p.yaw}}; }

}  // namespace

const Stone* Terrain::find(const std::string& name) const {
  for (const Stone& s : stones) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

namespace {

Terrain fromTerrainIo(const terrain_io::Terrain& t) {
  Terrain out;
  for (const terrain_io::Stone& s : t.stones) out.stones.push_back({s.name(), s.vertices(), s.z()});
  return out;
}

std::string formatPoint(const Eigen::Vector2d& p) {
  char buffer[80];
  std::snprintf(buffer, sizeof(buffer), "(%.6g, %.6g)", p.x(), p.y());
  return buffer;
}

// How far p lies outside the convex polygon (either orientation): the largest distance beyond
// an edge's line, <= 0 inside.
double outsideDistance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  double area2 = 0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double orientation = area2 >= 0 ? 1.0 : -1.0;
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d d = p - polygon[i];
    const double len = e.norm();
    if (!(len > 0)) continue;
    worst = std::max(worst, -orientation * (e.x() * d.y() - e.y() * d.x()) / len);
  }
  return worst;
}

// A foothold of a plan checked against its terrain: the named stone exists, the point is on it
// (or, without a name, on some stone), its height is the stone's.
void checkFoothold(const Terrain& terrain, const std::string& stone_name,
                   const Eigen::Vector3d& foot, bool z_given, const std::string& where) {
  constexpr double kTol = 1e-6;  // m, as footstep_planner's ValidatePlan
  const Eigen::Vector2d p = foot.head<2>();
  if (!stone_name.empty()) {
    const Stone* stone = terrain.find(stone_name);
    if (stone == nullptr) {
      throw InputError(where + "_stone: unknown stone \"" + spot_io::Printable(stone_name) +
                       "\" (not in the terrain)");
    }
    const double miss = outsideDistance(stone->polygon, p);
    if (!(miss <= kTol)) {  // NaN (overflowing coordinates) is off the stone too
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "%.6g", miss);
      throw InputError(where + ": foothold " + formatPoint(p) + " is not on its stone '" +
                       spot_io::Printable(stone_name) + "' (off by " + buffer + " m)");
    }
    if (z_given && std::abs(foot.z() - stone->z) > kTol) {
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "height %.6g differs from the stone's z %.6g",
                    foot.z(), stone->z);
      throw InputError(where + "_z: " + buffer + " (stone '" + spot_io::Printable(stone_name) +
                       "')");
    }
    return;
  }
  for (const Stone& s : terrain.stones) {
    if (outsideDistance(s.polygon, p) <= kTol) return;
  }
  throw InputError(where + ": foothold " + formatPoint(p) + " is not on any stone");
}

}  // namespace

Terrain parseTerrain(const std::string& json_text) {
  try {
    return fromTerrainIo(terrain_io::ParseTerrainJson(json_text, "terrain"));
  } catch (const terrain_io::TerrainError& e) {
    throw InputError(e.what());
  }
}

Terrain loadTerrain(const std::string& path) {
  try {
    return fromTerrainIo(terrain_io::LoadTerrainFile(path));
  } catch (const terrain_io::TerrainError& e) {
    throw InputError(e.what());
  }
}

PairPlan parsePlan(const std::string& json_text, const Terrain* terrain) {
  const json j = parseJson(json_text, "plan");
  PairPlan plan;
  plan.status = str(field(j, "status", "plan"), "plan.status");
  if (plan.status != "optimal" && plan.status != "feasible") {
    throw InputError("plan.status: expected \"optimal\" or \"feasible\", got \"" +
                     spot_io::Printable(plan.status) + "\"");
  }
  if (j.contains("cost") && j["cost"].is_number()) plan.cost = j["cost"].get<double>();
  const json& steps = field(j, "steps", "plan");
  if (!steps.is_array() || steps.empty()) {
    throw InputError("plan.steps: expected a non-empty array");
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string where = "plan.steps[" + std::to_string(i) + "]";
    const json& s = steps[i];
    PlanStep st;
    const Eigen::Vector2d l = point2(field(s, "left", where), where + ".left");
    const Eigen::Vector2d r = point2(field(s, "right", where), where + ".right");
    auto stoneName = [&](const char* key) {
      return s.contains(key) && !s[key].is_null() ? str(s[key], where + "." + key) : std::string();
    };
    st.left_stone = stoneName("left_stone");
    st.right_stone = stoneName("right_stone");
    auto height = [&](const char* key, const std::string& stone) {
      if (s.contains(key) && !s[key].is_null()) return number(s[key], where + "." + key);
      if (terrain != nullptr) {
        if (const Stone* st_ptr = terrain->find(stone)) return st_ptr->z;
      }
      return 0.0;
    };
    st.left = Eigen::Vector3d(l.x(), l.y(), height("left_z", st.left_stone));
    st.right = Eigen::Vector3d(r.x(), r.y(), height("right_z", st.right_stone));
    if (terrain != nullptr) {
      checkFoothold(*terrain, st.left_stone, st.left, s.contains("left_z") && !s["left_z"].is_null(),
                    where + ".left");
      checkFoothold(*terrain, st.right_stone, st.right,
                    s.contains("right_z") && !s["right_z"].is_null(), where + ".right");
    }
    if (s.contains("moved") && !s["moved"].is_null()) {
      const std::string m = str(s["moved"], where + ".moved");
      if (m == "left") {
        st.moved = Side::kLeft;
      } else if (m == "right") {
        st.moved = Side::kRight;
      } else {
        throw InputError(where + ".moved: expected null, \"left\" or \"right\", got \"" +
                         spot_io::Printable(m) + "\"");
      }
    }
    if (i > 0) {
      const PlanStep& prev = plan.steps.back();
      const bool lchg = (st.left - prev.left).norm() > 1e-9;
      const bool rchg = (st.right - prev.right).norm() > 1e-9;
      if (lchg && rchg) throw InputError(where + ": both front feet move (one at a time expected)");
      if (st.moved && ((*st.moved == Side::kLeft && rchg) || (*st.moved == Side::kRight && lchg))) {
        throw InputError(where + ": \"moved\" disagrees with the footholds");
      }
      if (!st.moved && (lchg || rchg)) st.moved = lchg ? Side::kLeft : Side::kRight;
    }
    plan.steps.push_back(std::move(st));
  }
  return plan;
}

PairPlan loadPlan(const std::string& path, const Terrain* terrain) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "plan file");
  } catch (const spot_io::IoError& e) {
    throw InputError(e.what());
  }
  try {
    return parsePlan(text, terrain);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string gaitToJson(const Model& model, const GaitResult& gait) {
  json out;
  out["status"] = gait.is_success() ? "ok" : "unreachable";
  out["joint_names"] = model.joint_names;
  json stances = json::array();
  for (const Stance& s : gait.stances) {
    json st;
    json feet;
    for (Leg leg : kAllLegs) feet[std::string(legName(leg))] = vec(s.feet[legIndex(leg)]);
    st["feet"] = feet;
    st["swing"] = s.swing ? json(std::string(legName(*s.swing))) : json(nullptr);
    st["body"] = pose(s.body);
    st["q"] = vec(s.q);
    st["com"] = vec(s.com);
    st["body_adjusted"] = s.body_adjusted;
    if (s.support) {
      st["support"] = {{"body", pose(s.support->body)},
                       {"q_liftoff", vec(s.support->q_liftoff)},
                       {"q_touchdown", vec(s.support->q_touchdown)},
                       {"com_liftoff", vec(s.support->com_liftoff)},
                       {"com_touchdown", vec(s.support->com_touchdown)},
                       {"margin", s.support->margin},
                       {"leg_margin", s.support->leg_margin}};
    } else {
      st["support"] = nullptr;
    }
    stances.push_back(st);
  }
  out["stances"] = stances;
  out["hind_steps_skipped"] = gait.hind_steps_skipped;
  out["backtracks"] = gait.backtracks;
  out["catch_up_steps"] = gait.catch_up_steps;
  if (!gait.is_success()) {
    out["error"] = {{"plan_step", gait.failed_plan_step},
                    {"foot", gait.failed_leg ? json(std::string(legName(*gait.failed_leg)))
                                             : json(nullptr)},
                    {"reason", gait.message}};
  }
  return out.dump(2);
}

}  // namespace spot_kinematics
