// A CGNS time series of a moving-mesh run that ParaView plays back (docs/design.md §1): the
// motion's side of it. Per output frame the mesh's rigid placement gives the moved node
// coordinates, r_i = r_cg + d_cg + R (r_b − r_cg) (none for a frame at the reference
// placement, R = I and no CG travel), and the caller gives the cell fields and the wall
// fields (the motion runs: CoefPressure); the file itself, its layout and its resume are
// dynstab/series_cgns.hpp's. Given a FlowReference the file also holds ReferenceState and
// FlowEquationSet (dynstab/cgns_nodes.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dynstab/cgns_nodes.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/series_cgns.hpp"
#include "dynstab/solver/field_precision.hpp"
#include "dynstab/solver/flow_reference.hpp"

namespace dynstab::motion {

/// One cell-centred field, values in the mesh's cell order [n_cells]; exponents of mass,
/// length, time, temperature, angle (DimensionalExponents), none for a
/// NondimensionalParameter (Mach).
using io::CellField;

/// Units of a frame's fields: SI (DataClass Dimensional, DimensionalUnits kg m s K rad) or
/// the solver's (NormalizedByUnknownDimensional: ρ∞ = c∞ = 1, lengths in D).
using io::FieldUnits;

/// How a frame's arrays (fields and moved coordinates) are stored (field_precision.hpp).
using solver::FieldPrecision;

/// The rigid placement of the mesh at one output frame.
struct Placement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();          // body → inertial
  Eigen::Vector3d cg_body = Eigen::Vector3d::Zero();        // rotation centre, D
  Eigen::Vector3d cg_displacement = Eigen::Vector3d::Zero();  // CG travel since t = 0, D

  /// The mesh as written (R = I, no CG travel): the frame needs no coordinates of its own.
  bool is_reference() const { return R == Eigen::Matrix3d::Identity() && cg_displacement.isZero(0.0); }
};

class SolutionSeries {
 public:
  /// Starts the file `path` (a temporary beside it until close()) with `mesh`, its fields
  /// stored in `precision`, with the ReferenceState and FlowEquationSet of `reference` when
  /// given (then every frame's units must be the reference's: SI with a Dimensional). A
  /// `resumable` series writes to AtomicOutput::resumable_temp_path(path) and leaves it there
  /// when it is not closed, for resume().
  SolutionSeries(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, bool resumable = false,
                 FieldPrecision precision = FieldPrecision::real_double,
                 std::optional<solver::FlowReference> reference = std::nullopt);
  /// Reopens the resumable temporary of a series that stopped, keeping its frames of steps
  /// ≤ last_step and removing those after it (written after the run's last checkpoint).
  /// Throws IoError when there is no such file, it cannot be read as a series of `mesh`, or
  /// its fields are not stored in `precision`.
  static std::unique_ptr<SolutionSeries> resume(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                                                long last_step,
                                                FieldPrecision precision = FieldPrecision::real_double);
  SolutionSeries(const SolutionSeries&) = delete;
  SolutionSeries& operator=(const SolutionSeries&) = delete;
  ~SolutionSeries();

  /// Appends a frame at step `step`, time `time`: the cell fields and, on the wall base, the
  /// `wall_fields`, one value per wall face in the order of solver::wall_pressure_coefficient
  /// (patch after patch). Throws IoError, or InputError when a field's size is not the mesh's
  /// cell (wall face) count, the field names change between frames, or the units are not
  /// the reference's.
  void add_frame(int step, double time, const Placement& placement, std::span<const CellField> fields,
                 FieldUnits units = FieldUnits::solver, std::span<const CellField> wall_fields = {});
  /// Number of frames written so far.
  int frames() const { return file_->frames(); }
  /// Renames the file onto its target. Without close(), the temporary file is removed.
  void close();

  /// Names used inside the file for frame k (0-based).
  static std::string grid_name(int frame) { return io::SeriesFile::grid_name(frame); }
  static std::string solution_name(int frame) { return io::SeriesFile::solution_name(frame); }

  /// Bytes of the arrays of one frame, and of the wall base's own (io::SeriesFile's).
  static std::uint64_t frame_bytes(std::int64_t n_nodes, std::int64_t n_cells, std::size_t n_fields,
                                   FieldPrecision precision, bool reference_placement = false,
                                   std::int64_t n_wall_nodes = 0, std::int64_t n_wall_faces = 0,
                                   std::size_t n_wall_fields = 0) {
    return io::SeriesFile::frame_bytes(n_nodes, n_cells, n_fields, precision, reference_placement, n_wall_nodes,
                                       n_wall_faces, n_wall_fields);
  }
  static std::uint64_t wall_base_bytes(std::int64_t n_wall_nodes, std::int64_t n_wall_faces) {
    return io::SeriesFile::wall_base_bytes(n_wall_nodes, n_wall_faces);
  }

 private:
  SolutionSeries(const mesh::UnstructuredMesh& mesh, std::unique_ptr<io::SeriesFile> file);

  const mesh::UnstructuredMesh& mesh_;
  std::unique_ptr<io::SeriesFile> file_;
};

}  // namespace dynstab::motion
