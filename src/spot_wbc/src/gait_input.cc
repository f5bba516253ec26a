#include "spot_wbc/gait_input.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "spot_io/json.h"
#include "spot_io/text.h"

namespace spot_wbc {
namespace {

using nlohmann::json;
using spot_kinematics::Leg;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw GaitInputError("gait: " + where + ": " + what);
}

const json& field(const json& o, const char* key, const std::string& where) {
  if (!o.is_object() || !o.contains(key)) fail(where, std::string("missing \"") + key + "\"");
  return o[key];
}

double number(const json& v, const std::string& where) {
  if (!v.is_number()) fail(where, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(where, "not finite");
  // Positions (m), angles (rad): anything this large is not a gait (and overflows squares).
  if (std::abs(d) > 1e6) fail(where, "magnitude above 10^6");
  return d;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& v, const std::string& where) {
  if (!v.is_array() || static_cast<int>(v.size()) != N) {
    fail(where, "expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out(i) = number(v[static_cast<std::size_t>(i)], where + "/" + std::to_string(i));
  return out;
}

spot_kinematics::BodyPose pose(const json& v, const std::string& where) {
  spot_kinematics::BodyPose p;
  p.xyz = vec<3>(field(v, "xyz", where), where + "/xyz");
  p.yaw = number(field(v, "yaw", where), where + "/yaw");
  return p;
}

}  // namespace

std::vector<spot_kinematics::Stance> parseGait(const std::string& text) {
  json j;
  try {
    j = spot_io::ParseJson(text, "gait");
  } catch (const spot_io::IoError& e) {
    throw GaitInputError(std::string("gait: malformed JSON: ") + e.problem());
  }
  if (j.is_object() && j.contains("status") && j["status"] != "ok") {
    fail("/status", "the gait is not \"ok\" (spot_gait could not build it)");
  }
  const json& st = field(j, "stances", "");
  if (!st.is_array() || st.size() < 2) fail("/stances", "expected an array of at least 2 stances");
  std::vector<spot_kinematics::Stance> out;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const std::string where = "/stances/" + std::to_string(k);
    spot_kinematics::Stance s;
    const json& feet = field(st[k], "feet", where);
    for (Leg leg : spot_kinematics::kAllLegs) {
      const std::string name(spot_kinematics::legName(leg));
      s.feet[static_cast<std::size_t>(spot_kinematics::legIndex(leg))] =
          vec<3>(field(feet, name.c_str(), where + "/feet"), where + "/feet/" + name);
    }
    const json& sw = field(st[k], "swing", where);
    if (!sw.is_null()) {
      if (!sw.is_string()) fail(where + "/swing", "expected a leg name or null");
      try {
        s.swing = spot_kinematics::legFromName(sw.get<std::string>());
      } catch (const std::invalid_argument&) {
        fail(where + "/swing", "unknown leg \"" + spot_io::Printable(sw.get<std::string>()) + "\"");
      }
    }
    if (k > 0 && !s.swing) fail(where + "/swing", "stance after the first needs a swing leg");
    s.body = pose(field(st[k], "body", where), where + "/body");
    s.q = vec<12>(field(st[k], "q", where), where + "/q");
    if (st[k].contains("support") && st[k]["support"].is_object()) {
      spot_kinematics::SupportPhase sp;
      sp.body = pose(field(st[k]["support"], "body", where + "/support"), where + "/support/body");
      s.support = sp;
    }
    if (k > 0) {
      for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
        if (static_cast<Leg>(l) == *s.swing) continue;
        if ((s.feet[static_cast<std::size_t>(l)] - out.back().feet[static_cast<std::size_t>(l)]).norm() > 1e-9) {
          fail(where + "/feet", std::string(spot_kinematics::legName(static_cast<Leg>(l))) +
                                    " moved but the swing leg is " +
                                    std::string(spot_kinematics::legName(*s.swing)));
        }
      }
    }
    out.push_back(s);
  }
  return out;
}

std::vector<spot_kinematics::Stance> loadGait(const std::string& path) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "gait file");
  } catch (const spot_io::IoError& e) {
    throw GaitInputError(e.what());
  }
  try {
    return parseGait(text);
  } catch (const GaitInputError& e) {
    throw GaitInputError(path + ": " + e.what());
  }
}

std::vector<StepSpec> stepsFromStances(const std::vector<spot_kinematics::Stance>& stances) {
  std::vector<StepSpec> steps;
  auto state = [](const spot_kinematics::Stance& s) {
    StanceState st;
    st.feet = s.feet;
    st.body = s.body;
    st.q = s.q;
    if (s.support) st.support_body = s.support->body;
    return st;
  };
  for (std::size_t k = 1; k < stances.size(); ++k) {
    if (!stances[k].swing) throw std::invalid_argument("stance " + std::to_string(k) + " has no swing leg");
    StepSpec sp;
    sp.start = state(stances[k - 1]);
    sp.end = state(stances[k]);
    sp.swing = *stances[k].swing;
    steps.push_back(sp);
  }
  return steps;
}

}  // namespace spot_wbc
