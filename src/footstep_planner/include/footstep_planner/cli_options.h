#pragma once
/// @file
/// Header-only (CLI11): the planner's common command-line options, declared once for every CLI
/// that plans (footstep_plan, spot_pipeline): --step, --sprawl-x, --sprawl-y, --lr-margin,
/// --no-lr-margin, --heading, --time-limit. Include only from programs that use CLI11.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

#include "footstep_planner/planner_options.h"

namespace footstep_planner {

/// What the options parse into before they become PlannerOptions.
struct PlannerCliOptions {
  std::string heading;
  double lr_margin = 0.0;
  bool no_lr_margin = false;
  double time_limit = 0.0;
  CLI::Option* lr_margin_option = nullptr;
  CLI::Option* time_limit_option = nullptr;
};

/// Adds the options to `app`; their defaults are `o`'s (shown in --help). `prefix` starts each
/// description ("planner: " in spot_pipeline).
inline void AddPlannerCliOptions(CLI::App& app, PlannerOptions& o, PlannerCliOptions& cli,
                                 const std::string& prefix = "") {
  cli.heading = ToString(o.heading);
  app.add_option("--step", o.step, prefix + "max |dx|, |dy| of a swing foot per step [m]")
      ->capture_default_str();
  app.add_option("--sprawl-x", o.sprawl_x, prefix + "max |x_l - x_r| [m]")->capture_default_str();
  app.add_option("--sprawl-y", o.sprawl_y, prefix + "max |y_l - y_r| [m]")->capture_default_str();
  cli.lr_margin = o.lr_margin.value_or(0.0);
  cli.lr_margin_option = app.add_option(
      "--lr-margin", cli.lr_margin,
      prefix + "left-right margin delta [m] along --heading (default: " +
          (o.lr_margin ? std::to_string(*o.lr_margin) : std::string("none")) + ")");
  app.add_flag("--no-lr-margin", cli.no_lr_margin, prefix + "no left-right margin");
  app.add_option("--heading", cli.heading, prefix + "+x, -x, +y or -y")->capture_default_str();
  cli.time_limit_option =
      app.add_option("--time-limit", cli.time_limit, prefix + "wall-clock time limit of the plan, graph building included [s] (default: none)");
}

/// Puts the parsed values into `o`; "" or the problem (the option named). Call after parse().
/// The numbers' ranges are CheckPlannerOptions'.
inline std::string ApplyPlannerCliOptions(const PlannerCliOptions& cli, PlannerOptions* o) {
  const auto h = ParseHeading(cli.heading);
  if (!h) return "--heading must be +x, -x, +y or -y, got \"" + cli.heading + "\"";
  o->heading = *h;
  const bool lr_given = cli.lr_margin_option && cli.lr_margin_option->count() > 0;
  if (cli.no_lr_margin && lr_given) return "--lr-margin and --no-lr-margin exclude each other";
  if (cli.no_lr_margin) o->lr_margin.reset();
  if (lr_given) o->lr_margin = cli.lr_margin;
  if (cli.time_limit_option && cli.time_limit_option->count() > 0) {
    // The default (none) is infinity; a given limit must be finite and in range.
    if (!std::isfinite(cli.time_limit) || !(cli.time_limit > 0) ||
        cli.time_limit > kMaxPlannerTimeLimit) {
      return "option time_limit (--time-limit) must be in (0, " + std::to_string(kMaxPlannerTimeLimit) +
             "] s, got " + std::to_string(cli.time_limit);
    }
    o->solve.time_limit = cli.time_limit;
  }
  return "";
}

}  // namespace footstep_planner
