#pragma once
#include "bench_rows.hpp"

#include <vector>

namespace sg::bench {
// Steps of the mixed soft-rigid packing of data/examples/deposit_200_srm30.toml
// at 0.3 s (deposited once): soft query grids rebuilt every step (the cost
// before they were kept) against kept within their margin.
std::vector<Row> mixed_step_rows(int steps);
}  // namespace sg::bench
