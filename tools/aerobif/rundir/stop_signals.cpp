#include "aerobif/rundir/stop_signals.hpp"

#include <atomic>
#include <csignal>

namespace aerobif {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_stop_flag{false};
struct sigaction g_previous[3];

extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
  g_stop_flag.store(true);
  // The next one of these ends the process: a stop that hangs can still be overruled.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int s : kSignals) sigaction(s, &dfl, nullptr);
}

}  // namespace

StopSignals::StopSignals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : kSignals) sigaddset(&sa.sa_mask, s);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read or sleep returns at once
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &g_previous[i]);
}

StopSignals::~StopSignals() {
  // A stop already asked for keeps the default handlers (the process is on its way out).
  if (g_stop_signal.load() != 0) return;
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
}

bool stop_requested() { return g_stop_signal.load() != 0; }

const std::atomic<bool>& stop_flag() { return g_stop_flag; }

const char* stop_signal_name() {
  switch (g_stop_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "";
  }
}

}  // namespace aerobif
