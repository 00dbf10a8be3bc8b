#pragma once
// Checkpoints, schema "softgrain-checkpoint" version 1 (docs/checkpoints.md):
// everything a run needs to continue bit for bit, i.e. the World's dynamic
// state (bodies, soft nodes, walls, energy accumulators, step and time, the
// broad-phase candidates with their tangential springs) and the protocol's
// loop state (next output times, counters, the time series so far).
//
// The static part (shapes, materials, EFG models, contact table) is not
// stored: it is rebuilt from the run's config.toml, and the checkpoint is
// checked against it (body kinds and shapes, node counts, dt, config text).
// No random numbers are drawn after the setup, so the seed alone restores
// the random state.
//
// Files are written to NAME.tmp, flushed and renamed; a run keeps the newest
// two, so a checkpoint cut short by a kill or a full disk never replaces
// the last complete one. Reading treats the file as hostile and rejects it
// (InputError) unless the restored state hashes to the value stored with it.
#include "core/run_output.hpp"
#include "core/world.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sg {

constexpr int checkpoint_schema_version = 1;

// What the protocol (deposition, oedometer) keeps across a restart.
struct ProtocolState {
  std::string protocol;    // "deposit"
  std::string config;      // effective configuration the run started from (config.toml)
  std::vector<std::pair<std::string, double>> values;  // loop state by name (counters exact as doubles)
  std::string timeseries;  // timeseries.csv up to this step
  // The protocol's records at full precision (the oedometer's rows, which its
  // summary fits), row-major with `table_width` columns; empty: none.
  std::vector<double> table;
  int table_width = 0;
  double value(const std::string& name) const;          // std::out_of_range if missing
  void set(const std::string& name, double v);
};

// A configuration's text without the one line a resume may change, the
// simulated-time limit (run.max_time, stop.max_time): what must match
// between a checkpoint and the run directory's config.toml.
std::string config_fixed_part(const std::string& config);

void write_checkpoint(const World& w, const ProtocolState& p, const std::string& path);

// Restores the checkpoint into w, which was built from the run's config
// (the same bodies in the same order). On any problem w is left unchanged
// and InputError says what is wrong with the file.
ProtocolState read_checkpoint(const std::string& path, World& w);

// The checkpoints of one run: DIR/step_<12-digit step>.h5, newest two kept.
class CheckpointStore {
 public:
  explicit CheckpointStore(std::string dir);
  // Writes the checkpoint of the current step, then removes all but the
  // newest two. Returns its path.
  std::string save(const World& w, const ProtocolState& p) const;
  std::vector<std::string> files() const;  // newest first
  // Restores the newest checkpoint that reads back whole; the reasons for
  // rejecting newer ones are appended to `rejected` and those files renamed
  // to NAME.rejected. InputError if none.
  std::pair<std::string, ProtocolState> restore_latest(World& w, std::vector<std::string>& rejected) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

// The checkpoint store of a fresh run in dir: an earlier run's checkpoints
// there (an output directory reused with --force) are removed first, since
// the store keeps the newest two by step and would drop the new run's.
CheckpointStore fresh_checkpoints(const RunDirectory& dir);

// The one-line messages of a run stopped early, shared by the protocols:
// after a blow-up, its diagnosis and the newest good checkpoint kept (or
// that there is none yet); after a stop request (a signal, or a test's step
// limit), where its checkpoint is and the command that continues the run.
std::string blow_up_stop_message(const std::string& diagnosis, const CheckpointStore& store);
std::string interrupted_message(const World& w, const std::string& checkpoint, const std::string& resume_command);


}  // namespace sg
