// Issue 9: each kind of blow-up, provoked on purpose in a small packing, is
// caught after the step and diagnosed: the kind, the bodies or contact, the
// step, dt and the stiffness/mass pair that bounds it, what to change.
#include "core/blowup.hpp"
#include "core/checkpoint.hpp"
#include "core/deposition.hpp"
#include "geometry/input_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace sg {
namespace {
namespace fs = std::filesystem;

DepositionConfig small(double disk_fraction = 0.0, double soft_fraction = 0.0) {
  DepositionConfig c;
  c.seed = 2;
  c.box_width = 0.3;
  c.box_height = 0.3;
  c.count = 12;
  c.disk_fraction = disk_fraction;
  c.soft_fraction = soft_fraction;
  return c;
}

BlowUpLimits limits(const DepositionConfig& c, double pe_ref) {
  BlowUpLimits l;
  l.max_depth = c.max_depth_fraction * c.diameter;
  l.lo = Vec2(-c.diameter, -c.diameter);
  l.hi = Vec2(c.box_width + c.diameter, INFINITY);
  l.pe_ref = pe_ref;
  return l;
}

// Two steps in (the energy input is counted from step 1).
struct Scene {
  DepositionConfig c;
  World w;
  double pe1;
  explicit Scene(const DepositionConfig& cfg) : c(cfg), w(build_deposition(cfg)) {
    w.step();
    pe1 = w.energy().gravity;
    w.step();
  }
  Diagnosis after_step() {
    w.step();
    return diagnose(w, limits(c, pe1));
  }
};

bool has(const Diagnosis& d, const std::string& s) { return d.message.find(s) != std::string::npos; }

// Every diagnosis names the step, dt and the pair that bounds it.
void expect_context(const Diagnosis& d) {
  EXPECT_TRUE(has(d, "at step ")) << d.message;
  EXPECT_TRUE(has(d, "dt = ")) << d.message;
  EXPECT_TRUE(has(d, "set by body ")) << d.message;
  EXPECT_TRUE(has(d, " Pa/m on m = ")) << d.message;
  EXPECT_TRUE(has(d, "time.safety") || has(d, "contact.kn") || has(d, "node_spacing")) << d.message;
}

TEST(BlowUp, ASaneStepIsNoBlowUp) {
  Scene s(small());
  EXPECT_FALSE(s.after_step()) << s.after_step().message;
}

TEST(BlowUp, NaNVelocityIsDiagnosedAsNonFinite) {
  Scene s(small());
  s.w.bodies().v[3] = Vec2(NAN, 0);
  const Diagnosis d = s.after_step();
  EXPECT_EQ(d.kind, BlowUp::non_finite) << d.message;
  EXPECT_TRUE(has(d, "body 3 ")) << d.message;
  expect_context(d);
}

TEST(BlowUp, AGrainOutsideTheBoxIsDiagnosed) {
  Scene s(small());
  s.w.bodies().x[2] = Vec2(5.0, 0.1);
  const Diagnosis d = s.after_step();
  EXPECT_EQ(d.kind, BlowUp::outside) << d.message;
  EXPECT_TRUE(has(d, "body 2 left the box")) << d.message;
  expect_context(d);
}

// Two disks pushed 3 mm into each other: beyond 5% of d = 2 mm.
TEST(BlowUp, DeepPenetrationNamesTheContact) {
  Scene s(small(1.0));
  s.w.bodies().x[1] = s.w.bodies().x[0] + Vec2(s.c.diameter - 0.003, 0);
  const Diagnosis d = s.after_step();
  EXPECT_EQ(d.kind, BlowUp::penetration) << d.message;
  EXPECT_TRUE(has(d, "bodies 0 and 1 overlap by 0.00")) << d.message;
  expect_context(d);
}

// 30 m/s out of nowhere: energy created without work input.
TEST(BlowUp, EnergyGrowthWithoutWorkInputIsDiagnosed) {
  Scene s(small());
  s.w.bodies().v[5] = Vec2(0, 30);
  const Diagnosis d = s.after_step();
  EXPECT_EQ(d.kind, BlowUp::energy) << d.message;
  EXPECT_TRUE(has(d, "fastest body 5 at 30")) << d.message;
  expect_context(d);
}

// A soft grain mirrored in place: every element has J < 0.
TEST(BlowUp, AnInvertedSoftGrainIsDiagnosed) {
  Scene s(small(0.0, 0.5));
  const SoftBodies& sb = s.w.soft();
  const int body = sb.body[0];
  const double xc = s.w.bodies().x[body].x();
  for (int j = sb.node_start[0]; j < sb.node_start[1]; ++j) s.w.soft().p[j].x() = 2 * xc - sb.p[j].x();
  try {
    s.w.step();
    ADD_FAILURE() << "an inverted grain must stop the step";
  } catch (const std::domain_error& e) {
    const Diagnosis d = diagnose_inverted(s.w, e.what());
    EXPECT_EQ(d.kind, BlowUp::inverted);
    EXPECT_TRUE(has(d, "soft body " + std::to_string(body))) << d.message;
    EXPECT_TRUE(has(d, "<= 0")) << d.message;
    expect_context(d);
  }
}

// Through the run: the stop is a SimulationError with the diagnosis, the
// time series up to it is written and the last good checkpoint kept.
TEST(BlowUp, ARunStopsWithTheDiagnosisAndKeepsItsLastCheckpoint) {
  DepositionConfig c = small();
  c.max_depth_fraction = 1e-4;  // 4 um: the first real contact is too deep
  c.checkpoint_interval = 0.002;
  const std::string dir = (fs::temp_directory_path() / "softgrain_blowup_run").string();
  fs::remove_all(dir);
  try {
    run_deposition(c, {dir, false, false});
    ADD_FAILURE() << "the run must stop";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("penetration: "), std::string::npos) << m;
    EXPECT_NE(m.find("last good checkpoint"), std::string::npos) << m;
  }
  EXPECT_TRUE(fs::exists(dir + "/timeseries.csv"));
  const std::vector<std::string> kept = CheckpointStore(dir + "/checkpoints").files();
  ASSERT_FALSE(kept.empty());
  World w = build_deposition(c);
  EXPECT_NO_THROW(read_checkpoint(kept.front(), w));
}

}  // namespace
}  // namespace sg
