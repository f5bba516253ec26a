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

json ParseJson(const std::string& text, const char* what) {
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

Terrain FromTerrainIo(const terrain_io::Terrain& t) {
  Terrain out;
  for (const terrain_io::Stone& s : t.stones) out.stones.push_back({s.name(), s.vertices(), s.z()});
  out.centerline = t.centerline;
  return out;
}

namespace {

std::string FormatPoint(const Eigen::Vector2d& p) {
  char buffer[80];
  std::snprintf(buffer, sizeof(buffer), "(%.6g, %.6g)", p.x(), p.y());
  return buffer;
}

// How far p lies outside the convex polygon (either orientation): the largest distance beyond
// an edge's line, <= 0 inside.
double OutsideDistance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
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
void CheckFoothold(const Terrain& terrain, const std::string& stone_name,
                   const Eigen::Vector3d& foot, bool z_given, const std::string& where) {
  constexpr double kTol = 1e-6;  // m, as footstep_planner's ValidatePlan
  const Eigen::Vector2d p = foot.head<2>();
  if (!stone_name.empty()) {
    const Stone* stone = terrain.find(stone_name);
    if (stone == nullptr) {
      throw InputError(where + "_stone: unknown stone \"" + spot_io::Printable(stone_name) +
                       "\" (not in the terrain)");
    }
    const double miss = OutsideDistance(stone->polygon, p);
    if (!(miss <= kTol)) {  // NaN (overflowing coordinates) is off the stone too
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "%.6g", miss);
      throw InputError(where + ": foothold " + FormatPoint(p) + " is not on its stone '" +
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
    if (OutsideDistance(s.polygon, p) <= kTol) return;
  }
  throw InputError(where + ": foothold " + FormatPoint(p) + " is not on any stone");
}

}  // namespace

Terrain ParseTerrain(const std::string& json_text) {
  try {
    return FromTerrainIo(terrain_io::ParseTerrainJson(json_text, "terrain"));
  } catch (const terrain_io::TerrainError& e) {
    throw InputError(e.what());
  }
}

Terrain LoadTerrain(const std::string& path) {
  try {
    return FromTerrainIo(terrain_io::LoadTerrainFile(path));
  } catch (const terrain_io::TerrainError& e) {
    throw InputError(e.what());
  }
}

PairPlan ParsePlan(const std::string& json_text, const Terrain* terrain) {
  const json j = ParseJson(json_text, "plan");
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
    auto stone_name_of = [&](const char* key) {
      return s.contains(key) && !s[key].is_null() ? str(s[key], where + "." + key) : std::string();
    };
    st.left_stone = stone_name_of("left_stone");
    st.right_stone = stone_name_of("right_stone");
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
      CheckFoothold(*terrain, st.left_stone, st.left, s.contains("left_z") && !s["left_z"].is_null(),
                    where + ".left");
      CheckFoothold(*terrain, st.right_stone, st.right,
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

PairPlan LoadPlan(const std::string& path, const Terrain* terrain) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "plan file");
  } catch (const spot_io::IoError& e) {
    throw InputError(e.what());
  }
  try {
    return ParsePlan(text, terrain);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string GaitToJson(const Model& model, const GaitResult& gait) {
  json out;
  out["status"] = gait.is_success() ? "ok" : "unreachable";
  out["joint_names"] = model.joint_names;
  json stances = json::array();
  for (const Stance& s : gait.stances) {
    json st;
    json feet;
    for (Leg leg : kAllLegs) feet[std::string(LegName(leg))] = vec(s.feet[LegIndex(leg)]);
    st["feet"] = feet;
    st["swing"] = s.swing ? json(std::string(LegName(*s.swing))) : json(nullptr);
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
                    {"foot", gait.failed_leg ? json(std::string(LegName(*gait.failed_leg)))
                                             : json(nullptr)},
                    {"reason", gait.message}};
  }
  return out.dump(2);
}

namespace {

// The gait reader's context: every error names the source and the JSON path.
struct GaitReader {
  std::string source;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source + ": " + (where.empty() ? std::string("/") : where) + ": " + what);
  }
  const json& field(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object()) fail(where, "expected an object");
    if (!j.contains(key)) fail(where, std::string("missing \"") + key + "\"");
    return j[key];
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "not finite");
    if (std::abs(v) > 1e6) fail(where, "magnitude above 10^6");
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const json& j, const std::string& where) const {
    if (!j.is_array() || static_cast<int>(j.size()) != N) {
      fail(where, "expected an array of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out(i) = number(j[static_cast<std::size_t>(i)], where + "/" + std::to_string(i));
    return out;
  }
  BodyPose pose(const json& j, const std::string& where) const {
    BodyPose p;
    p.xyz = vec<3>(field(j, "xyz", where), where + "/xyz");
    p.yaw = number(field(j, "yaw", where), where + "/yaw");
    return p;
  }
  bool has(const json& j, const char* key) const { return j.contains(key) && !j[key].is_null(); }
};

}  // namespace

std::vector<Stance> ParseGait(const std::string& json_text, const Model* model, const std::string& source) {
  const GaitReader r{source};
  json j;
  try {
    j = spot_io::ParseJson(json_text, source.c_str());  // line and column; overflow (1e400) included
  } catch (const spot_io::IoError& e) {
    throw InputError(e.what());
  }
  if (!j.is_object()) r.fail("", "expected an object");
  if (j.contains("status") && j["status"] != "ok") {
    r.fail("/status", "the gait's status is " + spot_io::Printable(j["status"].dump(), 60) +
                          " (a partial gait: spot_gait could not build it), expected \"ok\"");
  }
  if (model != nullptr && j.contains("joint_names")) {
    const json& names = j["joint_names"];
    if (!names.is_array() || names.size() != model->joint_names.size()) {
      r.fail("/joint_names", "expected the model's " + std::to_string(model->joint_names.size()) + " joint names");
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!names[i].is_string() || names[i].get<std::string>() != model->joint_names[i]) {
        r.fail("/joint_names/" + std::to_string(i), "expected \"" + model->joint_names[i] + "\"");
      }
    }
  }
  const json& stances = r.field(j, "stances", "");
  if (!stances.is_array() || stances.empty()) r.fail("/stances", "expected a non-empty array");
  std::vector<Stance> out;
  out.reserve(stances.size());
  for (std::size_t k = 0; k < stances.size(); ++k) {
    const std::string w = "/stances/" + std::to_string(k);
    const json& s = stances[k];
    Stance st;
    const json& feet = r.field(s, "feet", w);
    for (Leg leg : kAllLegs) {
      const std::string name(LegName(leg));
      st.feet[static_cast<std::size_t>(LegIndex(leg))] =
          r.vec<3>(r.field(feet, name.c_str(), w + "/feet"), w + "/feet/" + name);
    }
    if (r.has(s, "swing")) {
      if (!s["swing"].is_string()) r.fail(w + "/swing", "expected a leg name or null");
      try {
        st.swing = LegFromName(s["swing"].get<std::string>());
      } catch (const std::invalid_argument&) {
        r.fail(w + "/swing", "unknown leg " + spot_io::Printable(s["swing"].dump(), 60));
      }
    }
    if (k == 0 && st.swing) r.fail(w + "/swing", "the first stance has no swing leg (expected null)");
    if (k > 0 && !st.swing) r.fail(w + "/swing", "a stance after the first needs its swing leg");
    st.body = r.pose(r.field(s, "body", w), w + "/body");
    st.q = r.vec<12>(r.field(s, "q", w), w + "/q");
    if (r.has(s, "com")) st.com = r.vec<3>(s["com"], w + "/com");
    if (s.contains("body_adjusted") && s["body_adjusted"].is_boolean()) {
      st.body_adjusted = s["body_adjusted"].get<bool>();
    }
    if (r.has(s, "support")) {
      const json& sp = s["support"];
      const std::string ws = w + "/support";
      SupportPhase p;
      p.body = r.pose(r.field(sp, "body", ws), ws + "/body");
      p.q_liftoff = r.vec<12>(r.field(sp, "q_liftoff", ws), ws + "/q_liftoff");
      p.q_touchdown = r.vec<12>(r.field(sp, "q_touchdown", ws), ws + "/q_touchdown");
      if (r.has(sp, "com_liftoff")) p.com_liftoff = r.vec<3>(sp["com_liftoff"], ws + "/com_liftoff");
      if (r.has(sp, "com_touchdown")) p.com_touchdown = r.vec<3>(sp["com_touchdown"], ws + "/com_touchdown");
      if (r.has(sp, "margin")) p.margin = r.number(sp["margin"], ws + "/margin");
      if (r.has(sp, "leg_margin")) p.leg_margin = r.number(sp["leg_margin"], ws + "/leg_margin");
      st.support = p;
    }
    if (k > 0 && !st.support) r.fail(w + "/support", "a stance after the first needs its support phase");
    if (k > 0) {
      for (Leg leg : kAllLegs) {
        if (leg == *st.swing) continue;
        const auto l = static_cast<std::size_t>(LegIndex(leg));
        if ((st.feet[l] - out.back().feet[l]).norm() > 1e-9) {
          r.fail(w + "/feet/" + std::string(LegName(leg)),
                 "moved, but this stance's swing leg is " + std::string(LegName(*st.swing)));
        }
      }
    }
    out.push_back(std::move(st));
  }
  return out;
}

std::vector<Stance> LoadGait(const std::string& path, const Model* model) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "gait file");  // size-limited (/dev/zero is refused)
  } catch (const spot_io::IoError& e) {
    throw InputError(e.what());
  }
  return ParseGait(text, model, path);
}

void CheckGaitOnTerrain(const std::vector<Stance>& stances, const Terrain& terrain,
                        const std::string& source, const std::string& terrain_source) {
  for (std::size_t k = 0; k < stances.size(); ++k) {
    for (Leg leg : kAllLegs) {
      const Eigen::Vector3d& p = stances[k].feet[static_cast<std::size_t>(LegIndex(leg))];
      const Stone* on = nullptr;
      for (const Stone& s : terrain.stones) {
        if (OutsideDistance(s.polygon, p.head<2>()) <= kGaitFootTolerance &&
            std::abs(p.z() - s.z) <= kGaitHeightTolerance) {
          on = &s;
          break;
        }
      }
      if (on != nullptr) continue;
      char where[200];
      std::snprintf(where, sizeof(where), "/stances/%zu/feet/%s (%.4g, %.4g, %.4g)", k,
                    std::string(LegName(leg)).c_str(), p.x(), p.y(), p.z());
      // Name the nearest stone in x-y to say what is wrong.
      const Stone* near = nullptr;
      double best = std::numeric_limits<double>::infinity();
      for (const Stone& s : terrain.stones) {
        const double d = OutsideDistance(s.polygon, p.head<2>());
        if (d < best) { best = d; near = &s; }
      }
      if (near != nullptr && best <= kGaitFootTolerance) {
        char what[160];
        std::snprintf(what, sizeof(what), "is not at the height of stone '%s' (z %.4g, off by more than %g m) of ",
                      spot_io::Printable(near->name, 60).c_str(), near->z, kGaitHeightTolerance);
        throw InputError(source + ": " + where + " " + what + terrain_source);
      }
      char within[48];
      std::snprintf(within, sizeof(within), " (within %g m)", kGaitFootTolerance);
      throw InputError(source + ": " + where + " is on no stone of " + terrain_source + within);
    }
  }
}

}  // namespace spot_kinematics
