// spot_wbc: whole-body centroidal trajectory per footstep of a gait (docs/formats.md).
// Exit codes: 0 every step solved and the file written; 1 internal error; 2 bad input;
// 3 some step failed (nothing written).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "spot_kinematics/model.h"
#include "spot_wbc/gait_input.h"
#include "spot_wbc/trajectory.h"

int main(int argc, char** argv) {
  CLI::App app{"spot_wbc: whole-body centroidal trajectory optimization per footstep (Ipopt)"};
  std::string gait_path, out_path, urdf;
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
  app.add_flag("--lbfgs", lbfgs, "limited-memory Hessian instead of the exact one");
  std::string hessian = spot_wbc::toString(o.hessian);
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
  if (o.knots < 4 || !(o.duration > 0.0) || !(o.mu >= 0.0) || !(rate > 0.0) || !(o.com_margin >= 0.0) ||
      o.ipopt.max_iter < 1) {
    std::cerr << "spot_wbc: need --knots >= 4, --duration > 0, --mu >= 0, --rate > 0, "
                 "--com-margin >= 0, --max-iter >= 1\n";
    return 2;
  }
  spot_kinematics::Model model;
  std::vector<spot_wbc::StepSpec> steps;
  try {
    model = urdf.empty() ? spot_kinematics::loadDefaultModel() : spot_kinematics::loadModel(urdf);
    steps = spot_wbc::stepsFromStances(spot_wbc::loadGait(gait_path));
  } catch (const std::exception& e) {
    std::cerr << "spot_wbc: " << e.what() << "\n";
    return 2;
  }
  try {
    const auto plan = spot_wbc::planGaitTrajectory(
        model, steps, o, [&steps](int k, int n, const spot_wbc::StepResult& r) {
          const std::string leg(spot_kinematics::legName(steps[static_cast<std::size_t>(k)].swing));
          std::printf("step %d/%d %s: %s, %d iterations, %.1f ms\n", k + 1, n, leg.c_str(),
                      r.is_success() ? "success" : r.message().c_str(), r.iterations, r.total_ms);
          std::fflush(stdout);
        });
    if (!plan.all_success()) {
      std::cerr << "spot_wbc: " << plan.failures() << " of " << plan.steps.size()
                << " steps failed; " << out_path << " not written\n";
      return 3;
    }
    const auto dense = spot_wbc::resampleTrajectory(plan, rate);
    spot_wbc::writeFileAtomically(out_path, spot_wbc::trajectoryToJson(model, plan, o, dense, rate));
    std::printf("wrote %s: %zu steps, %.3f s, %zu samples at %g Hz\n", out_path.c_str(),
                plan.steps.size(), plan.duration(), dense.size(), rate);
  } catch (const std::invalid_argument& e) {
    std::cerr << "spot_wbc: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spot_wbc: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
