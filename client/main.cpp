// gsph: command-line client of gsphd (see cli.hpp for subcommands and exit codes).
#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return gsph::client::runCli(args, std::cout, std::cerr);
}
