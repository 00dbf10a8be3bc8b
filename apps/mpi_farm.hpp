#pragma once
// Task farming with MPI (issue 8): `mpirun -np N softgrain sweep ...` spreads
// the runs of a sweep over N processes, on one machine or several that share
// the output directory. Without mpirun (or with one rank) a sweep is local.
#include <functional>

namespace sg::app {

class MpiFarm {
 public:
  // Joins the MPI job when this process was started by mpirun with more than
  // one rank; std::runtime_error if it was but softgrain was built without MPI.
  MpiFarm(int* argc, char*** argv);
  ~MpiFarm();
  MpiFarm(const MpiFarm&) = delete;
  MpiFarm& operator=(const MpiFarm&) = delete;
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  std::function<void()> barrier() const;

 private:
  int rank_ = 0, ranks_ = 1;
  bool joined_ = false;
};

}  // namespace sg::app
