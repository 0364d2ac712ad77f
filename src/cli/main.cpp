// octoguard: the command line.
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"octoguard: real-time robot arm collision monitor (Shaffer & Herb's N-objects octree)"};
  app.require_subcommand(1);
  bool verbose = false;
  auto* selfcheck = app.add_subcommand("selfcheck", "Check the geometry core on hand-computed cases of every primitive pair");
  selfcheck->add_flag("-v,--verbose", verbose, "Print every case");
  CLI11_PARSE(app, argc, argv);
  if (*selfcheck) return octoguard::cli::RunSelfCheck(verbose);
  return 2;
}
