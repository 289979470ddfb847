// Internal to clearway::sumo and its in-process module: the calls one Link makes to SUMO, always on the
// Link's worker thread. Two implementations share one exchange (session_impl.hpp): TraCI over a socket
// (libtraci, in cw_sumo) and libsumo in this process (the module clearway_libsumo, loaded at run time
// with dlopen, so that the game loads libsumo and its ~220 libraries only when asked to run SUMO in
// process, and libtraci and libsumo, which define the same TraCI types, never share one symbol scope).
#pragma once

#include <memory>
#include <string>

#include "clearway/sumo/link.hpp"

namespace cw::sumo::detail {

class Session {
 public:
  virtual ~Session() = default;
  // Connects (TraCI) or loads the simulation (libsumo) and returns SUMO's step length (s). Throws
  // std::exception with SUMO's message on failure.
  virtual double start(const LinkOptions& options) = 0;
  // One exchange: the ego written, one SUMO step, the vehicles around the ego read. Throws on failure.
  virtual void exchange(const EgoSample& ego, Snapshot& out) = 0;
  // Ends the connection or the simulation; a server already gone is no error.
  virtual void close() noexcept = 0;
};

std::unique_ptr<Session> make_traci_session();

// The in-process session from the module (CLEARWAY_LIBSUMO_MODULE, else beside the executable, else
// where this build or its installation put it). Fails, naming the file and what failed, with unavailable
// when there is no module or it does not load, bad_format when it lacks the entry point.
Result<std::unique_ptr<Session>> make_libsumo_session();

// The module's one exported symbol: extern "C" Session* clearway_libsumo_session_v1().
inline constexpr const char* kLibsumoEntry = "clearway_libsumo_session_v1";
using LibsumoEntry = Session* (*)();

}  // namespace cw::sumo::detail
