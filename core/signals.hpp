#pragma once
// SIGINT / SIGTERM during a run (DESIGN.md section 8). The first signal only
// raises a flag: the run finishes its step, writes a checkpoint and the
// partial time series, and stops with RunInterrupted (exit code 5); a second
// signal ends the process at once (_exit(128 + signal)), for a user who
// does not want to wait for the checkpoint.
//
// The flag is the one process-wide variable of the libraries: a signal
// handler can reach nothing else.
#include <sys/types.h>

#include <stdexcept>

namespace sg {

// Installs the handlers for its lifetime (the command line's run commands);
// the previous handlers come back when it goes.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

bool stop_requested();     // a first signal has arrived
// In a run process whose parent forwards its stop request (core/process_pool):
// a further signal from `parent` is not a second request.
void accept_forwarded_stop(pid_t parent);
int stop_signal();         // which one (0: none)
void clear_stop_request(); // tests

// A run stopped on request with a checkpoint to resume from.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sg
