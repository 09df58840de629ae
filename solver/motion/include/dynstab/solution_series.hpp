// A CGNS time series of a moving-mesh run that ParaView plays back (docs/design.md §1).
//
// One file, two bases. The first, one unstructured zone: the mesh as the mesher wrote it
// (sections, BC_t, families; GridCoordinates at the reference attitude, body frame), then per
// output frame k
//   GridCoordinates_k   the nodes moved rigidly to their inertial position at that step,
//                       r_i = r_cg + d_cg + R (r_b − r_cg), in D (length exponents, as the
//                       mesh's); none for a frame at the reference placement (R = I, no CG
//                       travel): its pointer names the mesh's own GridCoordinates
//   FlowSolution_k      cell-centred fields (GridLocation CellCenter), with DataClass and,
//                       for SI fields, DimensionalUnits and DimensionalExponents
// both RealSingle or RealDouble, the series' FieldPrecision (the mesh's own coordinates
// stay as the mesher wrote them, double), and, rewritten after every frame so that an interrupted run still plays back,
//   BaseIterativeData   TimeValues (t in D/c∞), IterationValues (steps, 32-bit integers:
//                       VTK's reader needs them so)
//   ZoneIterativeData   FlowSolutionPointers, GridCoordinatesPointers (ParaView ignores
//                       RigidGridMotion_t, so the moved coordinates are stored)
//   SimulationType      TimeAccurate;
// given a FlowReference, also ReferenceState and FlowEquationSet (dynstab/solver/cgns_nodes.hpp).
// The second, "wall" (solver::wall_base_name, cell dimension 2), when the frames carry wall
// fields: the wall patches' faces as solution.cgns's wall base writes them (a section per
// patch, named by family; the same ReferenceState), and per frame the moved wall nodes
// (GridCoordinates_k, or its own GridCoordinates at the reference placement) and a
// FlowSolution_k of the wall fields (the motion runs: CoefPressure), with its own
// BaseIterativeData and ZoneIterativeData of the same steps, so that the wall plays back
// beside the volume.
// The file is written under a temporary name and renamed onto its target by close().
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

#include "dynstab/atomic_file.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/solver/cgns_nodes.hpp"
#include "dynstab/solver/field_precision.hpp"

namespace dynstab::motion {

/// One cell-centred field, values in the mesh's cell order [n_cells].
struct CellField {
  CellField(std::string name_, std::span<const double> values_,
            std::optional<std::array<float, 5>> exponents_ = std::nullopt)
      : name(std::move(name_)), values(values_), exponents(exponents_) {}

  std::string name;  // CGNS SIDS name where there is one: Density, VelocityX, Pressure, ...
  std::span<const double> values;
  // Exponents of mass, length, time, temperature, angle (DimensionalExponents); none: a
  // NondimensionalParameter (Mach).
  std::optional<std::array<float, 5>> exponents;
};

/// Units of a frame's fields: SI (DataClass Dimensional, DimensionalUnits kg m s K rad) or
/// the solver's (NormalizedByUnknownDimensional: ρ∞ = c∞ = 1, lengths in D).
enum class FieldUnits { solver, si };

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
  int frames() const { return static_cast<int>(steps_.size()); }
  /// Renames the file onto its target. Without close(), the temporary file is removed.
  void close();

  /// Names used inside the file for frame k (0-based).
  static std::string grid_name(int frame);
  static std::string solution_name(int frame);

  /// Bytes of the arrays of one frame in `precision`: the moved coordinates of `n_nodes`
  /// nodes unless the frame is at the reference placement, and `n_fields` cell fields of
  /// `n_cells` values; on the wall base, as much for `n_wall_nodes` nodes and
  /// `n_wall_fields` fields of `n_wall_faces` values. The HDF5 node overhead (a few kB) is
  /// not counted.
  static std::uint64_t frame_bytes(std::int64_t n_nodes, std::int64_t n_cells, std::size_t n_fields,
                                   FieldPrecision precision, bool reference_placement = false,
                                   std::int64_t n_wall_nodes = 0, std::int64_t n_wall_faces = 0,
                                   std::size_t n_wall_fields = 0);
  /// Bytes of the wall base's own arrays (written once): its nodes' coordinates in double and
  /// the connectivity of `n_wall_faces` quadrilaterals.
  static std::uint64_t wall_base_bytes(std::int64_t n_wall_nodes, std::int64_t n_wall_faces);

 private:
  struct Reopen {};
  SolutionSeries(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, FieldPrecision precision,
                 Reopen);
  void write_iterative_data(int fn);

  const mesh::UnstructuredMesh& mesh_;
  std::unique_ptr<AtomicOutput> out_;
  std::string shown_;
  FieldPrecision precision_;
  std::optional<solver::FlowReference> reference_;
  solver::WallSurface wall_;
  int wall_base_ = 0;  // index of the wall base once written (0: none)
  std::vector<int> steps_;
  std::vector<double> times_;
  std::vector<std::string> grids_;  // per frame: its GridCoordinates node (in both bases)
  std::vector<std::string> field_names_, wall_field_names_;
};

}  // namespace dynstab::motion
