// graspd/client/cli.h: graspctl's command line (CLI11): flags, help, dispatch, exit codes.
#pragma once

namespace graspd::client {

// Parses argv, runs the subcommand and returns graspctl's exit code (exit_codes.h); never
// throws. main() is just this.
int RunGraspctl(int argc, char** argv);

}  // namespace graspd::client
