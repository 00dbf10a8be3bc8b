#pragma once
// Whether a loop of the step is worth an OpenMP team.
//
// libgomp ends every parallel region at a team barrier whose last thread
// wakes the others with a futex system call, also in a team of one thread
// (or under a false `if` clause). The step has four such loops, so a
// one-thread run (every simulation of a diagnosis or a sweep) made four
// system calls a step: 131 901 in a 33 000-step, 150-disc oedometer, whose
// loop took 1.40 s with them and 1.17 s without on this virtual machine
// (perf, strace -c, session 24). The loops therefore enter a team only when it has work for
// more than one thread, and otherwise run the same iterations in the same
// order on the calling thread: the results are the same bits either way
// (the team's reductions are a max and integer sums).
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {

// enough_work: the loop's own threshold (e.g. more than 64 bodies).
inline bool team_worthwhile(bool enough_work) {
#ifdef _OPENMP
  return enough_work && omp_get_max_threads() > 1 && !omp_in_parallel();
#else
  (void)enough_work;
  return false;
#endif
}

}  // namespace sg
