// graspctl: the command-line client of graspd (see client/cli.h and `graspctl --help`).
#include "client/cli.h"

int main(int argc, char** argv) {
  return graspd::client::RunGraspctl(argc, argv);
}
