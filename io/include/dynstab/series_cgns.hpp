// The CGNS form of a moving-mesh run's time series, which ParaView plays back
// (docs/design.md §1). The motion code says what each frame is (dynstab/solution_series.hpp:
// the rigid placement, the fields); this class writes it.
//
// One file, two bases. The first, one unstructured zone: the mesh as the mesher wrote it
// (sections, BC_t, families; GridCoordinates at the reference attitude, body frame), then per
// output frame k
//   GridCoordinates_k   the nodes at their moved position of that step, in D (length
//                       exponents, as the mesh's); none for a frame at the reference
//                       placement: its pointer names the mesh's own GridCoordinates
//   FlowSolution_k      cell-centred fields (GridLocation CellCenter), with DataClass and,
//                       for SI fields, DimensionalUnits and DimensionalExponents
// both RealSingle or RealDouble, the series' FieldPrecision (the mesh's own coordinates
// stay as the mesher wrote them, double), and, rewritten after every frame so that an
// interrupted run still plays back,
//   BaseIterativeData   TimeValues (t in D/c∞), IterationValues (steps, 32-bit integers:
//                       VTK's reader needs them so)
//   ZoneIterativeData   FlowSolutionPointers, GridCoordinatesPointers (ParaView ignores
//                       RigidGridMotion_t, so the moved coordinates are stored)
//   SimulationType      TimeAccurate;
// given ReferenceValues, also ReferenceState and FlowEquationSet (dynstab/cgns_nodes.hpp).
// The second, "wall" (wall_base_name, cell dimension 2), when the frames carry wall
// fields: the wall patches' faces as solution.cgns's wall base writes them (a section per
// patch, named by family; the same ReferenceState), and per frame the moved wall nodes
// (GridCoordinates_k, or its own GridCoordinates at the reference placement) and a
// FlowSolution_k of the wall fields, with its own BaseIterativeData and ZoneIterativeData
// of the same steps, so that the wall plays back beside the volume.
// The file is written under a temporary name and renamed onto its target by close().
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dynstab/atomic_file.hpp"
#include "dynstab/cgns_nodes.hpp"
#include "dynstab/mesh.hpp"

namespace dynstab::io {

/// Node coordinates [3][nodes], in D.
using Coordinates = std::array<std::vector<double>, 3>;

class SeriesFile {
 public:
  /// Starts the file `path` (a temporary beside it until close()) with `mesh`, its frames'
  /// arrays stored in `precision`, with the ReferenceState and FlowEquationSet of `reference`
  /// when given (then every frame's units must be the reference's). A `resumable` series
  /// writes to AtomicOutput::resumable_temp_path(path) and leaves it there when it is not
  /// closed, for resume().
  SeriesFile(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, bool resumable,
             FieldPrecision precision, std::optional<ReferenceValues> reference);
  /// Reopens the resumable temporary of a series that stopped, keeping its frames of steps
  /// ≤ last_step and removing those after it. Throws IoError when there is no such file, it
  /// cannot be read as a series of `mesh`, or its fields are not stored in `precision`.
  static std::unique_ptr<SeriesFile> resume(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                                            long last_step, FieldPrecision precision);
  SeriesFile(const SeriesFile&) = delete;
  SeriesFile& operator=(const SeriesFile&) = delete;
  ~SeriesFile();

  /// The wall surface of the mesh: the wall base's nodes and the order of its elements.
  const WallSurface& wall() const { return wall_; }

  /// Appends a frame at step `step`, time `time`: the moved node coordinates (none at the
  /// reference placement; then also none for the wall), the cell fields and, on the wall
  /// base, the `wall_fields`, one value per wall face (patch after patch), with the moved
  /// coordinates of wall().nodes in `wall_nodes`. Throws IoError, or InputError when a
  /// field's size is not the mesh's cell (wall face) count, the field names change between
  /// frames, or the units are not the reference's.
  void add_frame(int step, double time, const Coordinates* nodes, std::span<const CellField> fields,
                 FieldUnits units, std::span<const CellField> wall_fields, const Coordinates* wall_nodes);
  /// Number of frames written so far.
  int frames() const { return static_cast<int>(steps_.size()); }
  /// Renames the file onto its target. Without close(), the temporary file is removed.
  void close();
  bool closed() const { return !out_; }

  /// Names used inside the file for frame k (0-based).
  static std::string grid_name(int frame);
  static std::string solution_name(int frame);

  /// Bytes of the arrays of one frame in `precision`: the moved coordinates of `n_nodes`
  /// nodes unless the frame is at the reference placement, and `n_fields` cell fields of
  /// `n_cells` values; on the wall base, as much for `n_wall_nodes` nodes and
  /// `n_wall_fields` fields of `n_wall_faces` values. The HDF5 node overhead (a few kB) is
  /// not counted.
  static std::uint64_t frame_bytes(std::int64_t n_nodes, std::int64_t n_cells, std::size_t n_fields,
                                   FieldPrecision precision, bool reference_placement, std::int64_t n_wall_nodes,
                                   std::int64_t n_wall_faces, std::size_t n_wall_fields);
  /// Bytes of the wall base's own arrays (written once): its nodes' coordinates in double and
  /// the connectivity of `n_wall_faces` quadrilaterals.
  static std::uint64_t wall_base_bytes(std::int64_t n_wall_nodes, std::int64_t n_wall_faces);

 private:
  struct Reopen {};
  SeriesFile(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, FieldPrecision precision, Reopen);
  void write_iterative_data(int fn);

  const mesh::UnstructuredMesh& mesh_;
  std::unique_ptr<AtomicOutput> out_;
  std::string shown_;
  FieldPrecision precision_;
  std::optional<ReferenceValues> reference_;
  WallSurface wall_;
  int wall_base_ = 0;  // index of the wall base once written (0: none)
  std::vector<int> steps_;
  std::vector<double> times_;
  std::vector<std::string> grids_;  // per frame: its GridCoordinates node (in both bases)
  std::vector<std::string> field_names_, wall_field_names_;
};

}  // namespace dynstab::io
