#include "core/signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace sg {
namespace {
std::atomic<int> pending{0};  // the first signal's number; lock-free, so async-signal-safe
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction old_int, old_term;

extern "C" void on_signal(int sig) {
  int none = 0;
  if (!pending.compare_exchange_strong(none, sig)) _exit(128 + sig);  // the second one: now
}
}  // namespace

StopSignals::StopSignals() {
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // file writes in progress are not cut short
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
