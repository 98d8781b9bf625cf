// A clean stop on request: SIGINT (Ctrl-C), SIGTERM (a batch scheduler's time limit, `kill`) and
// SIGHUP (a closed terminal) all ask the running command to stop at its next point, write what it
// has as "partial" and exit 3, so that the run can be restarted. A second signal of any of them
// ends the process at once (the run directory then still says "running": see the README).
#pragma once
#include <atomic>

namespace aerobif {

/// Installs the handlers for its lifetime and restores the previous ones after.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

/// True once a stop was asked for (stays true for the rest of the process).
bool stop_requested();
/// The same as a flag, for code that polls one (a Gmsh child process watched by cfd/).
const std::atomic<bool>& stop_flag();
/// The signal that asked for the stop ("SIGTERM"), "" when none did.
const char* stop_signal_name();

}  // namespace aerobif
