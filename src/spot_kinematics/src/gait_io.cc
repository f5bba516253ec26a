#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "spot_kinematics/gait.h"

namespace spot_kinematics {
namespace {

using nlohmann::json;

std::string readText(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw InputError(std::string("cannot open ") + what + " file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json parseJson(const std::string& text, const char* what) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(std::string(what) + ": invalid JSON: " + e.what());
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
    throw InputError(where + ": expected [x, y], got " + v.dump());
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

Terrain parseTerrain(const std::string& json_text) {
  const json j = parseJson(json_text, "terrain");
  const json& stones = field(j, "stones", "terrain");
  if (!stones.is_array()) throw InputError("terrain: \"stones\" must be an array");
  Terrain t;
  for (std::size_t i = 0; i < stones.size(); ++i) {
    const std::string where = "terrain: stones[" + std::to_string(i) + "]";
    Stone s;
    s.name = str(field(stones[i], "name", where), where + ".name");
    const json& poly = field(stones[i], "polygon", where);
    if (!poly.is_array() || poly.size() < 3) {
      throw InputError(where + ".polygon: expected at least 3 vertices");
    }
    for (std::size_t k = 0; k < poly.size(); ++k) {
      s.polygon.push_back(point2(poly[k], where + ".polygon[" + std::to_string(k) + "]"));
    }
    s.z = stones[i].contains("z") ? number(stones[i]["z"], where + ".z") : 0.0;
    t.stones.push_back(std::move(s));
  }
  return t;
}

Terrain loadTerrain(const std::string& path) {
  try {
    return parseTerrain(readText(path, "terrain"));
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

PairPlan parsePlan(const std::string& json_text, const Terrain* terrain) {
  const json j = parseJson(json_text, "plan");
  PairPlan plan;
  plan.status = str(field(j, "status", "plan"), "plan.status");
  if (plan.status != "optimal" && plan.status != "feasible") {
    throw InputError("plan.status: expected \"optimal\" or \"feasible\", got \"" + plan.status +
                     "\"");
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
    st.left_stone = s.contains("left_stone") ? str(s["left_stone"], where + ".left_stone") : "";
    st.right_stone = s.contains("right_stone") ? str(s["right_stone"], where + ".right_stone") : "";
    auto height = [&](const char* key, const std::string& stone) {
      if (s.contains(key) && !s[key].is_null()) return number(s[key], where + "." + key);
      if (terrain != nullptr) {
        if (const Stone* st_ptr = terrain->find(stone)) return st_ptr->z;
      }
      return 0.0;
    };
    st.left = Eigen::Vector3d(l.x(), l.y(), height("left_z", st.left_stone));
    st.right = Eigen::Vector3d(r.x(), r.y(), height("right_z", st.right_stone));
    if (s.contains("moved") && !s["moved"].is_null()) {
      const std::string m = str(s["moved"], where + ".moved");
      if (m == "left") {
        st.moved = Side::kLeft;
      } else if (m == "right") {
        st.moved = Side::kRight;
      } else {
        throw InputError(where + ".moved: expected null, \"left\" or \"right\", got \"" + m + "\"");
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
  try {
    return parsePlan(readText(path, "plan"), terrain);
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
