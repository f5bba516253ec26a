#pragma once
/// @file
/// The gait (spot_gait's gait.json, docs/formats.md) as a sequence of steps.

#include <stdexcept>
#include <string>
#include <vector>

#include "spot_kinematics/gait.h"
#include "spot_wbc/step.h"

namespace spot_wbc {

/// Malformed gait input; the message names the file and the JSON path.
class GaitInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses gait JSON text: "stances"[k] with "feet" (four legs), "swing" (null for k = 0, else a
/// leg name), "body" {"xyz", "yaw"}, "q" (12), optional "support" {"body"}.
/// @throws GaitInputError on malformed JSON, missing/mistyped fields, fewer than 2 stances, a
/// stance k >= 1 without a swing leg or moving another foot, or "status" other than "ok".
[[nodiscard]] std::vector<spot_kinematics::Stance> parseGait(const std::string& json_text);
/// Reads and parses a gait file. @throws GaitInputError (also if unreadable).
[[nodiscard]] std::vector<spot_kinematics::Stance> loadGait(const std::string& path);

/// Step k (k = 0..n-2) goes from stance k to stance k+1, swinging stance k+1's swing leg.
/// @throws std::invalid_argument if a stance k >= 1 has no swing leg.
[[nodiscard]] std::vector<StepSpec> stepsFromStances(const std::vector<spot_kinematics::Stance>& stances);

}  // namespace spot_wbc
