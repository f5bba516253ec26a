#pragma once
/// @file
/// The crawl's options on the command line (spot_pipeline and spot_pipeline_robustness): the
/// gait's CoM margin and crouch (spot_kinematics::GaitOptions) and the gait reference's support
/// margin, swing and shift timing (spot_control::GaitTrajectoryOptions). Their ranges are
/// checked by CheckPipelineOptions (CheckCrawlOptionRanges, pipeline.h).

#include <string>

#include <CLI/CLI.hpp>

#include "spot_pipeline/pipeline.h"

namespace spot_pipeline {

inline void AddCrawlCliOptions(CLI::App& app, PipelineOptions& o) {
  app.add_option("--com-margin", o.gait.com_margin,
                 "gait: m, CoM inside the support triangle of every swing, in [0, 1]")
      ->capture_default_str();
  app.add_option("--preferred-com-margins", o.gait.preferred_com_margins,
                 "gait: m, CoM margins tried before --com-margin, in order, comma separated (each in [0, 1]; "
                 "those <= --com-margin are skipped, so 0 turns them off)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--max-crouch", o.gait.max_crouch,
                 "gait: m, how far a support pose may lower the body, in [0, 0.15]")
      ->capture_default_str();
  app.add_option("--support-com-margin", o.gait_trajectory.support_com_margin,
                 "gait reference: m, wanted CoM margin of the searched support poses, in [0, 0.2]")
      ->capture_default_str();
  app.add_option("--support-torque-ratio", o.gait_trajectory.support_torque_ratio,
                 "gait reference: wanted max |static torque| / effort of the searched support poses, in [0.1, 1]")
      ->capture_default_str();
  app.add_option("--swing-height", o.gait_trajectory.swing_height,
                 "gait reference: m, foot lift at mid-swing, in [0.01, 0.3]")
      ->capture_default_str();
  app.add_option("--swing-duration", o.gait_trajectory.swing_duration,
                 "gait reference: s per swing, in [0.1, 5]")
      ->capture_default_str();
  app.add_option("--shift-duration", o.gait_trajectory.shift_duration,
                 "gait reference: s, minimum body shift before each swing, in [0.1, 5]")
      ->capture_default_str();
  app.add_option("--pre-swing-hold", o.gait_trajectory.pre_swing_hold,
                 "gait reference: s at the support pose before the foot lifts, in [0, 5]")
      ->capture_default_str();
  app.add_option("--zmp-excursion", o.gait_trajectory.zmp_excursion,
                 "gait reference: m, the shifts' ZMP excursion bound (0: off), in [0, 0.2]")
      ->capture_default_str();
  app.add_option("--swing-clearance", o.gait_trajectory.swing_clearance,
                 "gait reference: m, a swing path closer than this to another foot bulges outward (0: off), in [0, 0.5]")
      ->capture_default_str();
  app.add_option("--swing-max-bulge", o.gait_trajectory.swing_max_bulge,
                 "gait reference: m, the largest outward bulge of a swing, in [0, 0.15]")
      ->capture_default_str();
  app.add_option("--swing-terrain-clearance", o.gait_trajectory.swing_terrain_clearance,
                 "gait reference: m, swing lifts raised until the swing leg clears the stones higher than the swing's lower end by this (0: off), in [0, 0.1]")
      ->capture_default_str();
  app.add_option("--support-stance-clearance", o.gait_trajectory.support_stance_clearance,
                 "gait reference: m, wanted clearance of the legs from the stones higher than their feet at the support poses (0: off), in [0, 0.1]")
      ->capture_default_str();
  app.add_option("--swing-max-lift", o.gait_trajectory.swing_max_lift,
                 "gait reference: m, the highest raised swing lift, in [0.01, 0.4]")
      ->capture_default_str();
}

}  // namespace spot_pipeline
