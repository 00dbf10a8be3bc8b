#pragma once
#include "bench_rows.hpp"

#include <string>
#include <vector>

namespace sg::bench {

// Full-scale seed 001 runs (issue 8, row 4): 2000 grains of d = 4 cm, SRM-0
// (tests/bench/fullscale_srm0.toml) and SRM-30 (fullscale_srm30.toml), each
// deposited under gravity and then pressed by the oedometer piston at 5 cm/s
// (fullscale_oedometer.toml). Every command runs as a child process, timed
// whole as a user runs it, with the caller's OMP_NUM_THREADS; run
// directories under work_dir. which: "srm0", "srm30" or "" (both), or
// "quasistatic" (= "quasistatic_srm0") or "quasistatic_srm30": the packing pressed at 5 and at 2.5 cm/s
// (fullscale_oedometer_half.toml), the e-sigma_v curves compared where the
// inertial number is below 1e-3 (issue 4's quasi-static check).
std::vector<Row> fullscale_rows(const std::string& work_dir, const std::string& which);

}  // namespace sg::bench
