#include "sim/app/stop_signals.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <fstream>
#include <string>

namespace sphlab::app {

namespace {

std::atomic<int> first_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

struct sigaction previous_interrupt, previous_terminate;

extern "C" void ask_to_stop(int signal) {
  int none = 0;
  if (!first_signal.compare_exchange_strong(none, signal)) {
    // Asked twice: do what the signal does by default, now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

StopSignals::StopSignals() {
  first_signal = 0;
  struct sigaction action {};
  action.sa_handler = ask_to_stop;
  sigemptyset(&action.sa_mask);
  // Restarted, so a write or read that the signal interrupts goes on rather than failing.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_interrupt);
  sigaction(SIGTERM, &action, &previous_terminate);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_interrupt, nullptr);
  sigaction(SIGTERM, &previous_terminate, nullptr);
}

int StopSignals::received() const { return first_signal.load(); }

void end_with_supervising_timeout() {
  const pid_t parent = ::getppid();
  std::ifstream comm("/proc/" + std::to_string(parent) + "/comm");
  std::string name;
  if (!std::getline(comm, name) || name != "timeout") return;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent may have ended before the request was made: it then never fires.
  if (::getppid() != parent) std::raise(SIGKILL);
}

}  // namespace sphlab::app
