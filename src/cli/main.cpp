// octoguard: the command line.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"octoguard: real-time robot arm collision monitor (Shaffer & Herb's N-objects octree)"};
  app.require_subcommand(1);

  bool verbose = false;
  auto* selfcheck = app.add_subcommand("selfcheck", "Check the geometry core on hand-computed cases of every primitive pair");
  selfcheck->add_flag("-v,--verbose", verbose, "Print every case");

  octoguard::cli::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Replay a joint-angle trace through the monitor and report every event");
  run_cmd->add_option("scene", run.scene, "Scene file (JSON, docs/formats.md)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("trace", run.trace, "Trace file (CSV, docs/formats.md)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--index", run.index, "Spatial index: octree (the paper's incremental update), rebuild, reinsert, naive, grid")
      ->check(CLI::IsMember({"octree", "rebuild", "reinsert", "naive", "grid"}));
  run_cmd->add_option("--format", run.format, "Output: text (for people) or jsonl (JSON Lines, for programs)")
      ->check(CLI::IsMember({"text", "jsonl"}));
  run_cmd->add_flag("--stop-at-first", run.stop_at_first, "Stop at the first imminent collision, as the paper's program did");
  run_cmd->add_flag("-q,--quiet", run.quiet, "Print the summary only");
  run_cmd->add_option("--pictures", run.pictures, "Folder for an SVG picture of the first cycle of each new imminent pair");
  run_cmd->add_option("--clock", run.clock,
                      "The clock of the deadline check: steady (each cycle's computation against timing.compute_budget_s, "
                      "or the cycle when none is declared) or none (no deadline check)")
      ->check(CLI::IsMember({"steady", "none"}));
  run_cmd->add_option("--view", run.view, "Also write an interactive replay page (HTML, three.js inlined) of the run");
  run_cmd->footer("Exit code: 0 no event, 1 an imminent collision or a fault was seen, 2 bad usage or input.");
  octoguard::cli::RunOptions view;
  auto* view_cmd = app.add_subcommand("view", "Write an interactive replay page of a trace: one HTML file, offline");
  view_cmd->add_option("scene", view.scene, "Scene file (JSON, docs/formats.md)")->required()->check(CLI::ExistingFile);
  view_cmd->add_option("trace", view.trace, "Trace file (CSV, docs/formats.md)")->required()->check(CLI::ExistingFile);
  view_cmd->add_option("-o,--out", view.view, "The page to write (HTML)")->required();
  view_cmd->footer("Exit code: 0 written, 2 bad usage or input. The page: docs/formats.md, \"Replay pages\".");

  octoguard::cli::InterpolateOptions ip;
  auto* ip_cmd = app.add_subcommand("interpolate", "Make a trace from waypoints by joint-space interpolation within the speed bound");
  ip_cmd->add_option("scene", ip.scene, "Scene file")->required()->check(CLI::ExistingFile);
  ip_cmd->add_option("waypoints", ip.waypoints, "Waypoints (CSV: the trace's joint columns, optional hold_s)")
      ->required()->check(CLI::ExistingFile);
  ip_cmd->add_option("-o,--out", ip.out, "Trace file to write")->required();
  ip_cmd->add_option("--cycles", ip.cycles, "Pad (holding the last pose) or cut to this many cycles")->check(CLI::NonNegativeNumber);

  octoguard::cli::RenderOptions rd;
  auto* rd_cmd = app.add_subcommand("render", "Draw the workspace (SVG): top, front, side and oblique views to scale, the "
                                              "imminent pairs with their distance and clearance, optionally the octree's leaves");
  rd_cmd->add_option("scene", rd.scene, "Scene file")->required()->check(CLI::ExistingFile);
  rd_cmd->add_option("trace", rd.trace, "Trace file: replayed up to --cycle")->check(CLI::ExistingFile);
  rd_cmd->add_option("--cycle", rd.cycle, "Cycle to draw (default: the first imminent collision, else the last row)")
      ->check(CLI::NonNegativeNumber);
  rd_cmd->add_flag("--octree", rd.octree, "Draw the octree's leaves that hold a primitive");
  rd_cmd->add_option("--pair", rd.pair, "Two primitive names: draw that pair's distance and leaves")->expected(2);
  rd_cmd->add_option("-o,--out", rd.out, "SVG file to write")->required();
  rd_cmd->footer("Exit code: 0 written, 2 bad usage or input.");

  octoguard::cli::CheckOptions ck;
  auto* ck_cmd = app.add_subcommand("check", "Check a scene: pairs that overlap in the home pose, and pairs that collide in "
                                             "every sampled configuration (propose them as compatible)");
  ck_cmd->add_option("scene", ck.scene, "Scene file")->required()->check(CLI::ExistingFile);
  ck_cmd->add_option("--samples", ck.samples, "Configurations to sample within the joint limits")->check(CLI::Range(1, 10000000));
  ck_cmd->add_option("--seed", ck.seed, "Seed of the sampler");
  ck_cmd->footer("Exit code: 0 nothing to look at, 1 pairs overlap at home or in every sample, 2 bad usage or input.");

  octoguard::cli::BudgetOptions bg;
  auto* bg_cmd = app.add_subcommand("budget", "Print the work bound of one cycle, this machine's cost per work unit, and "
                                              "the compute budget they imply (timing.compute_budget_s)");
  bg_cmd->add_option("scene", bg.scene, "Scene file")->required()->check(CLI::ExistingFile);
  bg_cmd->add_option("--trace", bg.trace, "Calibration trace (default: every joint sweeping at 90 % of its limit)")
      ->check(CLI::ExistingFile);
  bg_cmd->add_option("--cycles", bg.cycles, "Cycles of the calibration sweep")->check(CLI::Range(2, 10000000));
  bg_cmd->add_option("--rounds", bg.rounds, "Rounds (each cycle's fastest is kept)")->check(CLI::Range(1, 1000));
  bg_cmd->footer("Exit code: 0 the predicted worst cycle fits (within cycle_s, and within a declared "
                 "compute_budget_s), 1 it does not, 2 bad usage or input.");

#ifdef OCTOGUARD_HAVE_URDF
  octoguard::cli::ImportOptions im;
  auto* im_cmd = app.add_subcommand("import", "Write the scene of a robot described by a URDF (and an SRDF): links, joints, "
                                              "conservative collision primitives, compatible pairs");
  im_cmd->add_option("urdf", im.urdf, "URDF file")->required()->check(CLI::ExistingFile);
  im_cmd->add_option("--srdf", im.srdf, "SRDF file (MoveIt): <disable_collisions> become compatible pairs")
      ->check(CLI::ExistingFile);
  im_cmd->add_option("--package", im.packages, "Folder of a package:// URI, NAME=DIR (repeatable)");
  im_cmd->add_option("--name", im.name, "Robot name in the scene (default: the URDF's)");
  im_cmd->add_option("--prefix", im.prefix, "Prepended to every link and joint name");
  im_cmd->add_option("--joint-velocity", im.joint_velocity,
                     "A joint's velocity limit, NAME=V in rad/s or m/s (repeatable): replaces the file's, and gives one to a "
                     "joint whose file value is absent, 0 or a placeholder");
  im_cmd->add_option("--max-speed", im.max_speed_mps, "The robot's speed bound in m/s, written as its max_speed_mps")
      ->check(CLI::Range(1e-9, 1e9));
  im_cmd->add_option("--fit-slack", im.fit_slack_m,
                     "The slack a mesh's cover aims at, in m (default 0.01): a mesh whose one primitive reaches further "
                     "beyond it is covered by several")
      ->check(CLI::Range(0.0, 10.0));
  im_cmd->add_option("--fit-max-primitives", im.fit_max_primitives,
                     "The most primitives the meshes of one URDF link are covered by (default 1: one primitive per mesh; "
                     "e.g. 16 for a cover within --fit-slack)")
      ->check(CLI::Range(1, 1000));
  im_cmd->add_option("--cycle", im.cycle_s, "timing.cycle_s of the scene written (s)")->check(CLI::Range(1e-5, 10.0));
  im_cmd->add_option("-o,--out", im.out, "Scene file to write")->required();
  im_cmd->footer("Exit code: 0 written, 2 bad usage or input.");
#endif

#ifdef OCTOGUARD_HAVE_ORACLE
  std::string case_path, shrink_out;
  auto* rp_cmd = app.add_subcommand("reproduce", "Replay a counterexample case file with the core and the exact oracle side by side");
  rp_cmd->add_option("case", case_path, "Case file (JSON, docs/formats.md)")->required()->check(CLI::ExistingFile);
  rp_cmd->add_option("--shrink", shrink_out, "Minimize the case while it still diverges and write it here");
  std::string picture;
  rp_cmd->add_option("--picture", picture, "SVG of the divergence: the primitives, their leaves, the exact distance");
  std::string rp_view;
  rp_cmd->add_option("--view", rp_view, "An interactive replay page (HTML) of the case up to its divergence, marked");
  rp_cmd->footer("Exit code: 0 the core and the oracle agree, 1 they diverge, 2 bad usage or input.");
#endif

  // An unknown subcommand is named (CLI11 would only say one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      std::fprintf(stderr, "octoguard: unknown subcommand \"%s\" (expected one of: %s; see octoguard --help)\n", argv[1],
                   names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*selfcheck) return octoguard::cli::RunSelfCheck(verbose);
  if (*run_cmd) return octoguard::cli::RunTrace(run);
  if (*view_cmd) {
    view.view_only = true;
    view.quiet = true;
    view.clock = "none";
    return octoguard::cli::RunTrace(view);
  }
  if (*ip_cmd) return octoguard::cli::RunInterpolate(ip);
  if (*ck_cmd) return octoguard::cli::RunCheck(ck);
  if (*rd_cmd) return octoguard::cli::RunRender(rd);
  if (*bg_cmd) return octoguard::cli::RunBudget(bg);
#ifdef OCTOGUARD_HAVE_URDF
  if (*im_cmd) return octoguard::cli::RunImport(im);
#endif
#ifdef OCTOGUARD_HAVE_ORACLE
  if (*rp_cmd) return octoguard::cli::RunReproduce(case_path, shrink_out, picture, rp_view);
#endif
  return 2;
}
