// The module clearway_libsumo: SUMO in this process through libsumo (Debian's libsumocpp), the same
// exchange as over TraCI (session_impl.hpp). Loaded at run time by make_libsumo_session() (link.cpp),
// never linked into a program: libsumo brings some 220 libraries and defines the TraCI types libtraci
// defines too.
#include <libsumo/libsumo.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "clearway/sumo/session_impl.hpp"

namespace cw::sumo::detail {

struct LibsumoApi {
  using Simulation = libsumo::Simulation;
  using Vehicle = libsumo::Vehicle;
  using VehicleType = libsumo::VehicleType;
  using Edge = libsumo::Edge;
  using Route = libsumo::Route;
  // In process a question is cheaper than a value on the subscription (session_impl.hpp).
  static constexpr bool kValuesOnce = true;
};

namespace {

// SUMO's "Error: …" lines of a log, one per line, or "" when there are none.
std::string error_lines(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, out;
  while (std::getline(in, line))
    if (line.starts_with("Error: ")) out += (out.empty() ? "" : "; ") + line.substr(7);
  return out;
}

}  // namespace

template <>
double ApiSession<LibsumoApi>::start(const LinkOptions& opt) {
  opt_ = opt;
  std::string log = opt.log_path;
  if (log.empty())
    log = (std::filesystem::temp_directory_path() / ("clearway-libsumo-" + std::to_string(getpid()) + ".log"))
              .string();
  // Warnings stay in the log, not on the game's console; errors go to both.
  std::vector<std::string> args = {"-c", opt.config, "--seed", seed_option(opt.seed), "--log", log};
  args.insert(args.end(), {"--no-step-log", "true", "--duration-log.disable", "true"});
  try {
    libsumo::Simulation::load(args);
  } catch (const std::exception& e) {
    const std::string why = error_lines(log);
    throw std::runtime_error("sumo: " + opt.config + ": " + (why.empty() ? std::string(e.what()) : why));
  }
  started_ = true;
  // The time and the vehicle count, read after every step as over TraCI.
  libsumo::Simulation::subscribe(std::vector<int>{libsumo::VAR_TIME, libsumo::VAR_MIN_EXPECTED_VEHICLES});
  return libsumo::Simulation::getDeltaT();
}

}  // namespace cw::sumo::detail

extern "C" __attribute__((visibility("default"))) cw::sumo::detail::Session* clearway_libsumo_session_v1();
extern "C" cw::sumo::detail::Session* clearway_libsumo_session_v1() {
  return new cw::sumo::detail::ApiSession<cw::sumo::detail::LibsumoApi>();
}
