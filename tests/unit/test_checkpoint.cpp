// Issue 9: a run stopped after N steps and resumed from its checkpoint ends
// bit-identical to the same run done straight (state hash, time series and
// final snapshot), for rigid and mixed soft-rigid packings; damaged or
// truncated checkpoints are rejected and the older one is used.
#include "core/checkpoint.hpp"
#include "core/deposition.hpp"
#include "core/signals.hpp"
#include "core/state_hash.hpp"
#include "geometry/input_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sg {
namespace {
namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "softgrain_checkpoint_test" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 30 angular grains and disks falling onto the base: contacts (and their
// tangential springs) form early, the bottom row touches the base by step
// ~500. ~10000 steps.
DepositionConfig rigid_config() {
  DepositionConfig c;
  c.seed = 5;
  c.max_time = 0.3;
  c.box_width = 0.4;
  c.box_height = 0.6;
  c.count = 30;
  c.disk_fraction = 0.2;
  c.checkpoint_interval = 0.05;
  return c;
}

// 24 grains, 30% soft EFG discs and 20% rigid disks; the first contacts
// form after ~3000 steps. ~8300 steps.
DepositionConfig mixed_config() {
  DepositionConfig c = rigid_config();
  c.seed = 3;
  c.max_time = 0.04;
  c.count = 24;
  c.soft_fraction = 0.3;
  c.checkpoint_interval = 0.01;
  return c;
}

// The text with the line that starts with `key = ` replaced.
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  const std::size_t a = text.find("\n" + key + " = ") + 1;
  return text.substr(0, a) + line + text.substr(text.find('\n', a));
}

struct Outcome {
  std::uint64_t hash;
  std::string series, final_h5;
};

Outcome outcome(const DepositionResult& r, const std::string& dir) {
  return {r.hash, slurp(dir + "/timeseries.csv"), slurp(dir + "/final.h5")};
}

Outcome straight(const DepositionConfig& c, const std::string& name) {
  const std::string dir = scratch(name);
  return outcome(run_deposition(c, {dir, false, false}), dir);
}

// Stops after `steps` (as on SIGTERM), then resumes to the end.
std::string interrupted(const DepositionConfig& c, const std::string& name, std::int64_t steps) {
  const std::string dir = scratch(name);
  RunOptions o{dir, false, false};
  o.stop_after_steps = steps;
  EXPECT_THROW(run_deposition(c, o), RunInterrupted);
  EXPECT_TRUE(fs::exists(dir + "/timeseries.csv")) << "the partial time series is written on a stop";
  return dir;
}

Outcome resumed(const std::string& dir) {
  RunOptions o{dir, false, false};
  o.resume = true;
  return outcome(resume_deposition(o), dir);
}

void expect_same(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_TRUE(a.series == b.series) << "timeseries.csv differs";
  EXPECT_TRUE(a.final_h5 == b.final_h5) << "final.h5 differs";
}

// The springs in the newest checkpoint: the restart must carry contact history.
std::size_t springs_in_newest(const DepositionConfig& c, const std::string& dir) {
  World w = build_deposition(c);
  std::vector<std::string> rejected;
  CheckpointStore(dir + "/checkpoints").restore_latest(w, rejected);
  std::size_t n = 0;
  for (const PairState& p : w.pairs()) n += p.springs.size();
  return n;
}

TEST(Checkpoint, RigidRunResumedEqualsStraightRun) {
  const DepositionConfig c = rigid_config();
  const Outcome ref = straight(c, "rigid_straight");
  const std::string dir = interrupted(c, "rigid_resumed", 5000);
  EXPECT_GT(springs_in_newest(c, dir), 0u);
  expect_same(resumed(dir), ref);
}

TEST(Checkpoint, MixedSoftRigidRunResumedEqualsStraightRun) {
  const DepositionConfig c = mixed_config();
  const Outcome ref = straight(c, "mixed_straight");
  const std::string dir = interrupted(c, "mixed_resumed", 6000);
  EXPECT_GT(springs_in_newest(c, dir), 0u);
  expect_same(resumed(dir), ref);
}

// The newest checkpoint cut in half (a kill while the disk filled): it is

// A servo wall's settings and integral state, and a protocol's record table,
// come back as written (the oedometer's hold and biaxial walls need them).
TEST(Checkpoint, ServoStateAndRecordTableComeBackExactly) {
  World w = build_deposition(rigid_config());
  for (int k = 0; k < 20; ++k) w.step();
  w.walls()[1].servo = {true, 1234.5, 0.37, 0.6, 0.02, 8, -3.25e-4, true};
  ProtocolState p;
  p.protocol = "test";
  p.table = {1, 2.5, NAN, 4, -5, 6};
  p.table_width = 3;
  const std::string path = scratch("servo") + ".h5";
  write_checkpoint(w, p, path);
  World back = build_deposition(rigid_config());
  const ProtocolState q = read_checkpoint(path, back);
  for (std::size_t k = 0; k < w.walls().size(); ++k) {
    const WallServo &a = w.walls()[k].servo, &b = back.walls()[k].servo;
    EXPECT_EQ(a.active, b.active) << k;
    EXPECT_EQ(a.stress, b.stress) << k;
    EXPECT_EQ(a.length, b.length) << k;
    EXPECT_EQ(a.relaxation, b.relaxation) << k;
    EXPECT_EQ(a.max_speed, b.max_speed) << k;
    EXPECT_EQ(a.integral_ratio, b.integral_ratio) << k;
    EXPECT_EQ(a.v_integral, b.v_integral) << k;
    EXPECT_EQ(a.capped, b.capped) << k;
  }
  EXPECT_TRUE(back.walls()[1].servo.active);
  ASSERT_EQ(q.table.size(), 6u);
  EXPECT_EQ(q.table_width, 3);
  EXPECT_EQ(q.table[1], 2.5);
  EXPECT_TRUE(std::isnan(q.table[2]));
  EXPECT_EQ(q.table[4], -5);
}

// rejected and the run continues, still exactly, from the one before.
TEST(Checkpoint, TruncatedNewestIsRejectedAndTheOlderUsed) {
  const DepositionConfig c = rigid_config();
  const Outcome ref = straight(c, "trunc_straight");
  const std::string dir = interrupted(c, "trunc_resumed", 5000);
  const std::vector<std::string> files = CheckpointStore(dir + "/checkpoints").files();
  ASSERT_EQ(files.size(), 2u) << "the newest two are kept";
  fs::resize_file(files[0], fs::file_size(files[0]) / 2);
  World w = build_deposition(c);
  EXPECT_THROW(read_checkpoint(files[0], w), InputError);
  expect_same(resumed(dir), ref);
  EXPECT_TRUE(fs::exists(files[0] + ".rejected")) << "the damaged file is set aside";
}

// Every truncation and many single-byte changes of a checkpoint: an
// InputError or (damage in unused bytes) the exact state, never a crash.
TEST(Checkpoint, DamagedFilesAreRejectedCleanly) {
  const DepositionConfig c = rigid_config();
  const std::string dir = interrupted(c, "damage", 1500);
  const std::string good = CheckpointStore(dir + "/checkpoints").files().front();
  const std::string bytes = slurp(good);
  const World fresh = build_deposition(c);
  World ref = fresh;
  read_checkpoint(good, ref);
  const std::string bad = dir + "/damaged.h5";
  int rejected = 0, tries = 0;
  for (std::size_t cut = 0; cut < bytes.size(); cut += bytes.size() / 23 + 1, ++tries) {
    std::ofstream(bad, std::ios::binary) << bytes.substr(0, cut);
    World w = fresh;
    try {
      read_checkpoint(bad, w);
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, tries) << "every truncated file must be rejected";
  for (std::size_t at = 0; at < bytes.size(); at += bytes.size() / 61 + 1) {
    std::string b = bytes;
    b[at] = static_cast<char>(b[at] ^ 0x5a);
    std::ofstream(bad, std::ios::binary) << b;
    World w = fresh;
    try {
      read_checkpoint(bad, w);
      EXPECT_EQ(state_hash(w), state_hash(ref)) << "byte " << at << " changed the state unnoticed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
    }
  }
}

TEST(Checkpoint, ResumeRefusesAChangedConfigButAllowsAnotherTimeLimit) {
  const DepositionConfig c = rigid_config();
  const std::string dir = interrupted(c, "changed", 300);
  const std::string cfg = slurp(dir + "/config.toml");
  std::ofstream(dir + "/config.toml", std::ios::binary) << with_line(cfg, "mu", "mu = 0.4");
  RunOptions o{dir, false, false};
  o.resume = true;
  try {
    resume_deposition(o);
    ADD_FAILURE() << "a changed friction must not resume";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only run.max_time may change"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/config.toml", std::ios::binary) << with_line(cfg, "max_time", "max_time = 0.012");
  EXPECT_NO_THROW(resume_deposition(o));
  try {  // the run is complete now
    resume_deposition(o);
    ADD_FAILURE() << "a complete run has nothing to resume";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("raise run.max_time"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, ResumeWithoutCheckpointOrDirectoryIsAnInputError) {
  RunOptions o{scratch("nothing_here"), false, false};
  o.resume = true;
  EXPECT_THROW(resume_deposition(o), InputError);
  fs::create_directories(o.out_dir);
  std::ofstream(o.out_dir + "/config.toml") << to_toml(rigid_config());
  EXPECT_THROW(resume_deposition(o), InputError);
}

}  // namespace
}  // namespace sg
