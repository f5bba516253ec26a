#pragma once
/// @file
/// The gait (spot_gait's gait.json, docs/formats.md) as a sequence of steps.

#include <vector>

#include "spot_kinematics/gait.h"
#include "spot_wbc/step.h"

namespace spot_wbc {

// Reading gait files: spot_kinematics::ParseGait / LoadGait (the one gait reader).

/// Step k (k = 0..n-2) goes from stance k to stance k+1, swinging stance k+1's swing leg.
/// @throws std::invalid_argument if there are fewer than 2 stances or a stance k >= 1 has no
/// swing leg.
[[nodiscard]] std::vector<StepSpec> StepsFromStances(const std::vector<spot_kinematics::Stance>& stances);

}  // namespace spot_wbc
