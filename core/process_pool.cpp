#include "core/process_pool.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/deposition.hpp"
#include "core/signals.hpp"
#include "geometry/input_error.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

namespace sg {
namespace {
[[noreturn]] void child(const ProcessTask& t, bool forward_stop, pid_t parent) {
  if (forward_stop) {
    // In its own process group a terminal's Ctrl-C reaches the parent only,
    // which then forwards one SIGTERM; a repeat from it is not the second
    // signal that ends a run before its checkpoint (core/signals.hpp). If
    // the parent dies, the run gets one SIGTERM too, and checkpoints.
    ::setpgid(0, 0);
    accept_forwarded_stop(parent);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::raise(SIGTERM);  // it died before the prctl
  }
  const int fd = ::open(t.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  int code = 1;
  try {
    code = t.body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    code = 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "error: simulation stopped: %s\n", e.what());
    code = 3;
  } catch (const RunInterrupted& e) {  // a stop signal: its checkpoint is written
    std::fprintf(stderr, "stopped: %s\n", e.what());
    code = 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    code = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);  // no atexit handlers or static destructors of the parent's state
}

int status_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}
}  // namespace

int hardware_jobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

std::vector<int> run_processes(const std::vector<ProcessTask>& tasks, int jobs,
                               const std::function<void(std::size_t, int)>& done, bool forward_stop) {
  std::vector<int> codes(tasks.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  bool forwarded = false;
  const pid_t self = ::getpid();
  std::fflush(nullptr);  // the children must not inherit unflushed parent output
  while ((next < tasks.size() && !stop_requested()) || !running.empty()) {
    // After a stop signal (StopSignals of the caller) no task starts.
    while (next < tasks.size() && !stop_requested() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("cannot start a run process: ") + std::strerror(errno));
      if (pid == 0) child(tasks[next], forward_stop, self);
      if (forward_stop) ::setpgid(pid, pid);  // also here: no window before the child's own call
      running[pid] = next++;
    }
    if (forward_stop && stop_requested() && !forwarded) {
      for (const auto& kv : running) ::kill(kv.first, SIGTERM);
      forwarded = true;
    }
    if (running.empty()) continue;  // a stop came between the checks: nothing to wait for
    int status = 0;
    // Forwarding polls (every 20 ms): a signal between the check above and a
    // blocking wait would leave the children running to their end.
    const pid_t pid = ::waitpid(-1, &status, forward_stop ? WNOHANG : 0);
    if (pid == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for run processes: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    codes[it->second] = status_code(status);
    done(it->second, codes[it->second]);
    running.erase(it);
  }
  return codes;
}

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

}  // namespace sg
