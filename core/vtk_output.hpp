#pragma once
// ParaView output: one VTK XML PolyData file (.vtp, ASCII) per snapshot and a
// .pvd collection that makes them a time series. One .vtp holds three kinds
// of cells, told apart by the cell array `cell_type`:
//   0 grain: a polygon per body through its contour nodes (soft grains: the
//            deformed ring interpolated from the field, contours/xy),
//   1 contact: a line from body_a's centre to body_b's centre (for a wall
//            contact, to the contact point),
//   2 wall: a line between the wall's end points.
// VTK orders cells lines first, then polygons; the cell arrays follow that
// order. Arrays and units: docs/vtk_output.md.
#include "core/snapshot.hpp"
#include "meshfree/soft_body.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sg {

// Soft-grain models by soft-shape index (ring stress and strain); may be
// empty when the snapshot has no soft grains.
using SoftModels = std::vector<std::shared_ptr<const mf::SoftModel>>;
SoftModels soft_models(const World& w);

std::string vtp_text(const SnapshotData& s, const SoftModels& m);

struct PvdEntry {
  double time = 0;   // [s]
  std::string file;  // relative to the .pvd
};
std::string pvd_text(const std::vector<PvdEntry>& e);

// Written during a run: dir/NAME.vtp for each snapshot NAME.h5 and
// dir/series.pvd, rewritten after each one so a stopped run leaves a
// readable series.
class VtkSeries {
 public:
  VtkSeries(std::string dir, SoftModels m);
  void add(const std::string& snapshot_path);

 private:
  std::string dir_;
  SoftModels models_;
  std::vector<PvdEntry> entries_;
};

// `softgrain export-vtk`: RUN_DIR/vtk/ from RUN_DIR/snapshots/*.h5. The soft
// models come from the deposition config of model_dir (RUN_DIR or, for an
// oedometer run, its packing). InputError if vtk/ exists and not force.
struct ExportResult {
  int files = 0;
  std::string dir;
};
ExportResult export_vtk(const std::string& run_dir, const std::string& model_dir, bool force);

}  // namespace sg
