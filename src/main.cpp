// cobuild: the command line (see cobuild --help).
#include <iostream>
#include <string>
#include <vector>

#include "cobuild/sim/cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return cobuild::sim::cli_main(args, std::cout, std::cerr);
}
