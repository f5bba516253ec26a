// spot_wbc: whole-body centroidal trajectory per footstep of a gait (docs/formats.md).
// Exit codes: 0 every step solved and the file written; 1 internal error; 2 bad input (an option
// outside its range, a bad gait, terrain or URDF, a gait off the --terrain's stones, an --out that cannot be written or is an input: all
// checked before any step is solved); 3 some step failed (nothing written).
//
// Option ranges: --knots [4, 50], --duration (0, 10] s, --mu [0, 10], --com-margin [0, 0.2] m,
// --torque-limit [0, 10] (0: off), --max-iter [1, 100000], --rate (0, 10000] Hz, and at most
// kMaxSamples (10^6) dense samples (steps x duration x 1.1 x rate).
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "spot_io/file.h"
#include "spot_kinematics/model.h"
#include "spot_wbc/gait_input.h"
#include "spot_wbc/trajectory.h"

namespace {

constexpr double kMaxSamples = 1e6;  // ~450 MB of trajectory text

// The first option outside its documented range (see the top of this file), or "".
std::string CheckOptions(const spot_wbc::WbcOptions& o, double rate) {
  struct Range {
    const char* flag;
    double value, lo, hi;
    bool open_low;
  };
  const Range ranges[] = {
      {"--knots", static_cast<double>(o.knots), 4, 50, false},
      {"--duration", o.duration, 0, 10, true},
      {"--mu", o.mu, 0, 10, false},
      {"--com-margin", o.com_margin, 0, 0.2, false},
      {"--torque-limit", o.torque_limit_ratio, 0, 10, false},
      {"--max-iter", static_cast<double>(o.ipopt.max_iter), 1, 100000, false},
      {"--rate", rate, 0, 10000, true},
  };
  for (const Range& r : ranges) {
    if (std::isfinite(r.value) && (r.open_low ? r.value > r.lo : r.value >= r.lo) &&
        r.value <= r.hi) {
      continue;
    }
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "%s must be in %s%g, %g], got %g", r.flag,
                  r.open_low ? "(" : "[", r.lo, r.hi, r.value);
    return buffer;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_wbc: whole-body centroidal trajectory optimization per footstep (Ipopt)"};
  std::string gait_path, out_path, urdf, terrain_path;
  spot_wbc::WbcOptions o;
  bool lbfgs = false, verbose = false, no_warm = false;
  double rate = 1000.0;
  app.add_option("--gait", gait_path, "gait.json from spot_gait")->required();
  app.add_option("--out", out_path, "trajectory file to write")->required();
  app.add_option("--knots", o.knots, "knots per step N (>= 4)")->capture_default_str();
  app.add_option("--duration", o.duration, "nominal step duration T (s)")->capture_default_str();
  app.add_option("--mu", o.mu, "friction coefficient")->capture_default_str();
  app.add_option("--com-margin", o.com_margin, "CoM margin inside the support polygon (m)")->capture_default_str();
  app.add_option("--torque-limit", o.torque_limit_ratio,
                 "static joint torques of the stance legs within this x effort (<= 0: off)")->capture_default_str();
  app.add_option("--max-iter", o.ipopt.max_iter, "Ipopt max_iter per step")->capture_default_str();
  app.add_option("--rate", rate, "dense resampling rate (Hz)")->capture_default_str();
  app.add_option("--urdf", urdf, "robot URDF (default: spot_kinematics' spot.urdf)");
  app.add_option("--terrain", terrain_path,
                 "the gait's terrain JSON: every foot of the gait must be on its stones (checked "
                 "before any step is solved)");
  app.add_flag("--lbfgs", lbfgs, "limited-memory Hessian instead of the exact one");
  std::string hessian = spot_wbc::ToString(o.hessian);
  app.add_option("--hessian", hessian,
                 "second derivatives: partial (without the kinematic chain's) or exact")
      ->check(CLI::IsMember({"partial", "exact"}))
      ->capture_default_str();
  app.add_flag("--no-warm-start", no_warm, "start every step from the interpolation guess");
  app.add_flag("-v,--verbose", verbose, "Ipopt output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  o.ipopt.exact_hessian = !lbfgs;
  o.hessian = hessian == "exact" ? spot_wbc::HessianModel::kExact : spot_wbc::HessianModel::kPartial;
  o.warm_start = !no_warm;
  o.ipopt.print_level = verbose ? 5 : 0;
  if (const std::string e = CheckOptions(o, rate); !e.empty()) {
    std::cerr << "spot_wbc: bad input: " << e << "\n";
    return 2;
  }
  try {
    spot_io::CheckOutputs({{"--out", out_path}},
                          {{"--gait", gait_path}, {"--urdf", urdf}, {"--terrain", terrain_path}});
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_wbc: bad input: " << e.what() << "\n";
    return 2;
  }
  spot_kinematics::Model model;
  std::vector<spot_wbc::StepSpec> steps;
  try {
    model = urdf.empty() ? spot_kinematics::LoadDefaultModel() : spot_kinematics::LoadModel(urdf);
    const auto stances = spot_kinematics::LoadGait(gait_path, &model);
    if (!terrain_path.empty()) {
      spot_kinematics::CheckGaitOnTerrain(stances, spot_kinematics::LoadTerrain(terrain_path), gait_path,
                                          terrain_path);
    }
    try {
      steps = spot_wbc::StepsFromStances(stances);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(gait_path + ": " + e.what());
    }
  } catch (const std::exception& e) {
    std::cerr << "spot_wbc: " << e.what() << "\n";
    return 2;
  }
  // The dense samples, at most: every step lasts at most (1 + total_time_slack) T.
  const double samples = static_cast<double>(steps.size()) * o.duration *
                         (1.0 + o.total_time_slack) * rate;
  if (!(samples <= kMaxSamples)) {
    std::fprintf(stderr,
                 "spot_wbc: bad input: %zu steps x --duration %g s x --rate %g Hz would give up to "
                 "%.3g dense samples, more than the limit of %.0f\n",
                 steps.size(), o.duration, rate, samples, kMaxSamples);
    return 2;
  }
  try {
    const auto plan = spot_wbc::PlanGaitTrajectory(
        model, steps, o, [&steps](int k, int n, const spot_wbc::StepResult& r) {
          const std::string leg(spot_kinematics::LegName(steps[static_cast<std::size_t>(k)].swing));
          std::printf("step %d/%d %s: %s, %d iterations, %.1f ms\n", k + 1, n, leg.c_str(),
                      r.is_success() ? "success" : r.message().c_str(), r.iterations, r.total_ms);
          std::fflush(stdout);
        });
    if (!plan.all_success()) {
      std::cerr << "spot_wbc: " << plan.failures() << " of " << plan.steps.size()
                << " steps failed; " << out_path << " not written\n";
      return 3;
    }
    const auto dense = spot_wbc::DenseReference(model, plan, rate);
    spot_io::WriteFileAtomically(out_path, spot_wbc::TrajectoryToJson(model, plan, o, dense, rate));
    std::printf("wrote %s: %zu steps, %.3f s, %zu samples at %g Hz\n", out_path.c_str(),
                plan.steps.size(), plan.duration(), dense.size(), rate);
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_wbc: cannot write the output: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "spot_wbc: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spot_wbc: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
