// clearway-bench-physics: runs cw::physics::bench_main (bench.hpp) until the clearway command wires
// `clearway bench physics` to it.
#include <iostream>
#include <string>
#include <vector>

#include "physics/bench.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return cw::physics::bench_main(args, std::cout);
}
