// spot_view DIR [--urdf spot.urdf] [--bundle spot_view.js] [--title T] [--quiet]
//
// Rebuilds DIR/replay.html from the run folder DIR (sim.csv, summary.json, terrain.json and,
// if present, plan.json), as spot_pipeline and spot_sim write it after a run.
// Exit codes: 0 written; 1 internal error; 2 bad input (the run folder, a file in it, the URDF
// or the bundle missing or malformed: the message names the file and field); nothing is
// written on failure.

#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spot_io/file.h>

#include "spot_view/replay.h"

int main(int argc, char** argv) {
  CLI::App app{"spot_view: the self-contained 3-D replay (replay.html) of a run folder"};
  std::string dir;
  spot_view::ReplayOptions o;
  bool quiet = false;
  app.add_option("dir", dir, "run folder (sim.csv, summary.json, terrain.json[, plan.json])")->required();
  app.add_option("--urdf", o.urdf_path, "Spot URDF (default: spot_kinematics' installed one)");
  app.add_option("--bundle", o.bundle_path, "viewer bundle (default: the installed share/spot_view/spot_view.js)");
  app.add_option("--title", o.title, "page title (default: \"Spot replay: <run folder>\")");
  app.add_flag("--quiet", quiet, "print nothing on success");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    const spot_view::ReplayResult r = spot_view::WriteReplay(dir, o);
    if (!quiet) {
      std::printf("spot_view: %s (%.1f MB, %zu samples, t %.2f..%.2f s%s%s%s)\n", r.path.c_str(),
                  static_cast<double>(r.bytes) / 1e6, r.log_rows, r.t0, r.t1,
                  r.has_reference ? ", reference" : ", no reference in the log",
                  r.has_com ? ", CoM" : ", no CoM in the log", r.has_plan ? ", plan" : "");
    }
    return 0;
  } catch (const spot_view::ReplayInputError& e) {
    std::cerr << "spot_view: error: " << e.what() << "\n";
    return 2;
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_view: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spot_view: internal error: " << e.what() << "\n";
    return 1;
  }
}
