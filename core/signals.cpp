#include "core/signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace sg {
namespace {
std::atomic<int> pending{0};  // the first signal's number; lock-free, so async-signal-safe
std::atomic<pid_t> forwarder{0};  // a run process's parent, which passes one stop on (0: none)
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<pid_t>::is_always_lock_free);

struct sigaction old_int, old_term;

extern "C" void on_signal(int sig, siginfo_t* info, void*) {
  int none = 0;
  if (pending.compare_exchange_strong(none, sig)) return;
  // A repeat from the forwarding parent is the same stop request (the
  // user's signal may have reached this process directly as well).
  const pid_t from = forwarder.load();
  if (from != 0 && info != nullptr && info->si_pid == from) return;
  _exit(128 + sig);  // the second one: now
}
}  // namespace

void accept_forwarded_stop(pid_t parent) { forwarder.store(parent); }

StopSignals::StopSignals() {
  struct sigaction sa{};
  sa.sa_sigaction = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_SIGINFO;  // file writes in progress are not cut short; the sender's pid
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

bool stop_requested() { return pending.load() != 0; }
int stop_signal() { return pending.load(); }
void clear_stop_request() { pending.store(0); }

}  // namespace sg
