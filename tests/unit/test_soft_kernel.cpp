// The EFG kernel's batch of kernel_lanes bodies gives the bits of the same
// bodies computed one by one (meshfree/soft_kernel.hpp): forces, energies,
// the Maxwell state and branch forces; the failing lane of an inverted batch
// is named. And the kernel's logarithm against std::log.
#include "meshfree/log_series.hpp"
#include "meshfree/soft_body.hpp"

#include "geometry/contour.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace sg::mf {
namespace {
using geom::Vec2;
constexpr int L = kernel_lanes;

std::vector<Vec2> strained(const SoftModel& m, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<Vec2> p = m.reference();
  for (Vec2& x : p) x = 1.02 * x + Vec2(0.3 + u(rng), -0.1 + u(rng));  // far from the origin, stretched
  return p;
}

bool same_bits(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec2)) == 0;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

struct Lanes {
  std::vector<std::vector<Vec2>> p, f, fb;
  std::vector<std::vector<double>> state;
  std::vector<MaxwellStep> mx;
};

Lanes make_lanes(const SoftModel& m, bool maxwell) {
  Lanes s;
  for (int l = 0; l < L; ++l) {
    s.p.push_back(strained(m, 3e-4, 10 + l));
    s.f.emplace_back(m.nodes());
    s.fb.emplace_back(m.nodes());
    s.state.emplace_back(maxwell ? maxwell_state_size * m.quadrature_points() : 0, 0.0);
  }
  for (int l = 0; l < L; ++l) s.mx.push_back(MaxwellStep{s.state[l].data(), 1e-5, s.fb[l].data(), 0});
  return s;
}

// Three calls (the Maxwell state advances), batched in `batch` and body by
// body in `single`; every output is compared bit for bit.
void expect_batch_equals_single(const SoftModel& m, bool maxwell) {
  Lanes batch = make_lanes(m, maxwell), single = make_lanes(m, maxwell);
  for (int call = 0; call < 3; ++call) {
    const Vec2* p[L];
    Vec2* f[L];
    MaxwellStep* mx[L] = {};
    double e[L];
    for (int l = 0; l < L; ++l) {
      batch.p[l][call] += Vec2(1e-5, -2e-5);  // a different state each call
      single.p[l][call] += Vec2(1e-5, -2e-5);
      p[l] = batch.p[l].data(), f[l] = batch.f[l].data();
      if (maxwell) mx[l] = &batch.mx[l];
    }
    m.internal_forces_batch(p, f, e, mx);
    for (int l = 0; l < L; ++l) {
      const double es = m.internal_forces(single.p[l].data(), single.f[l].data(), maxwell ? &single.mx[l] : nullptr);
      EXPECT_TRUE(same_bits(e[l], es)) << "lane " << l << " call " << call << ": " << e[l] << " vs " << es;
      EXPECT_TRUE(same_bits(batch.f[l], single.f[l])) << "lane " << l << " call " << call;
      if (maxwell) {
        EXPECT_TRUE(same_bits(batch.fb[l], single.fb[l])) << "lane " << l;
        EXPECT_TRUE(same_bits(batch.mx[l].energy, single.mx[l].energy)) << "lane " << l;
        EXPECT_EQ(0, std::memcmp(batch.state[l].data(), single.state[l].data(), batch.state[l].size() * sizeof(double)));
      }
    }
  }
}

TEST(SoftKernel, BatchEqualsSingleBodiesBitForBit) {
  SoftMaterial visco;
  visco.maxwell = MaxwellParams{0.3, 0.01};
  SoftSettings plain{0.004};
  plain.projected_volume = false;
  const geom::Contour l_shape{{0, 0}, {0.04, 0}, {0.04, 0.015}, {0.015, 0.015}, {0.015, 0.04}, {0, 0.04}};
  expect_batch_equals_single(SoftModel(geom::circle_polygon(0.02, 48), SoftMaterial{}, SoftSettings{0.004}), false);
  expect_batch_equals_single(SoftModel(geom::circle_polygon(0.02, 48), SoftMaterial{}, plain), false);
  expect_batch_equals_single(SoftModel(geom::circle_polygon(0.02, 48), visco, SoftSettings{0.004}), true);
  expect_batch_equals_single(SoftModel(l_shape, SoftMaterial{}, SoftSettings{0.003}), false);
}

TEST(SoftKernel, InvertedLaneIsNamed) {
  const SoftModel m(geom::circle_polygon(0.02, 48), SoftMaterial{}, SoftSettings{0.004});
  std::vector<std::vector<Vec2>> p(L, m.reference()), f(L, std::vector<Vec2>(m.nodes()));
  for (Vec2& x : p[2]) x = Vec2(x.x(), -x.y());  // mirrored: det F = -1 everywhere
  const Vec2* pl[L];
  Vec2* fl[L];
  double e[L];
  MaxwellStep* mx[L] = {};
  for (int l = 0; l < L; ++l) pl[l] = p[l].data(), fl[l] = f[l].data();
  try {
    m.internal_forces_batch(pl, fl, e, mx);
    ADD_FAILURE() << "no error for an inverted lane";
  } catch (const InvertedPoint& err) {
    EXPECT_EQ(2, err.lane);
    EXPECT_NE(std::string(err.what()).find("det F = -1"), std::string::npos) << err.what();
  }
}

// Over the range the kernel feeds it (0 < x < 1e100) and densely near 1,
// where J lives: within 4 ulp of std::log (which is within 1 ulp of ln).
TEST(SoftKernel, LogSeriesMatchesStdLog) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> wide(-230, 230), near1(-0.3, 0.3);
  long long worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = (i % 2) ? std::exp(wide(rng)) : 1 + near1(rng);
    const long long a = std::bit_cast<long long>(log_series(x)), b = std::bit_cast<long long>(std::log(x));
    worst = std::max(worst, std::llabs(a - b));
  }
  EXPECT_LE(worst, 4);
  EXPECT_EQ(0.0, log_series(1.0));
  EXPECT_DOUBLE_EQ(std::log(2.0), log_series(2.0));
  EXPECT_DOUBLE_EQ(std::log(1e-300), log_series(1e-300));
}

}  // namespace
}  // namespace sg::mf
