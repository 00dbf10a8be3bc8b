#pragma once
// Independent runs as child processes (fork, no exec): a crash, a blow-up or
// an exception in one run ends only its own process, and the others go on.
// At most `jobs` children run at once.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace sg {

struct ProcessTask {
  std::function<int()> body;  // runs in the child; returns its exit code
  std::string log;            // the child's stdout and stderr go to this file
};

// Runs every task; done(i, code) is called in the parent as task i ends
// (code: its exit status, or 128 + the signal that killed it). Exceptions
// in a child become "error: ..." in its log and exit codes 2 (bad input),
// 3 (simulation stopped), 5 (stopped by a signal, RunInterrupted) or 1
// (anything else), as on the command line. Once a stop signal has been
// requested (core/signals.hpp) no further task starts; the codes of tasks
// never started stay -1.
// forward_stop: each child runs in its own process group, and a stop
// request of the parent is sent on to the running children as one SIGTERM
// (they inherit the parent's StopSignals handlers, so each writes its
// checkpoint and exits 5).
std::vector<int> run_processes(const std::vector<ProcessTask>& tasks, int jobs,
                               const std::function<void(std::size_t, int)>& done, bool forward_stop = false);

int hardware_jobs();  // cores available to this process
void set_threads(int n);  // OpenMP threads of this process from here on (a child's runs)

}  // namespace sg
