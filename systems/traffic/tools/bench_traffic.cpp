// clearway-bench-traffic: runs cw::traffic::bench_main (bench.hpp) until the clearway command wires
// `clearway bench traffic` to it.
#include <iostream>
#include <string>
#include <vector>

#include "traffic/bench.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return cw::traffic::bench_main(args, std::cout);
}
