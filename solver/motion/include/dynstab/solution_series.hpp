// A CGNS time series of a moving-mesh run that ParaView plays back (DESIGN §1).
//
// One file, one base, one unstructured zone: the mesh as the mesher wrote it (sections,
// BC_t, families; GridCoordinates at the reference attitude, body frame), then per output
// frame k
//   GridCoordinates_k   the nodes moved rigidly to their inertial position at that step,
//                       r_i = r_cg + d_cg + R (r_b − r_cg), in D (length exponents, as the mesh's)
//   FlowSolution_k      cell-centred fields (GridLocation CellCenter), with DataClass and,
//                       for SI fields, DimensionalUnits and DimensionalExponents
// and, rewritten after every frame so that an interrupted run still plays back,
//   BaseIterativeData   TimeValues (t in D/c∞), IterationValues (steps, 32-bit integers:
//                       VTK's reader needs them so)
//   ZoneIterativeData   FlowSolutionPointers, GridCoordinatesPointers (ParaView ignores
//                       RigidGridMotion_t, so the moved coordinates are stored)
//   SimulationType      TimeAccurate.
// The file is written under a temporary name and renamed onto its target by close().
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dynstab/atomic_file.hpp"
#include "dynstab/mesh.hpp"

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

/// The rigid placement of the mesh at one output frame.
struct Placement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();          // body → inertial
  Eigen::Vector3d cg_body = Eigen::Vector3d::Zero();        // rotation centre, D
  Eigen::Vector3d cg_displacement = Eigen::Vector3d::Zero();  // CG travel since t = 0, D
};

class SolutionSeries {
 public:
  /// Starts the file `path` (a temporary beside it until close()) with `mesh`. A
  /// `resumable` series writes to AtomicOutput::resumable_temp_path(path) and leaves it
  /// there when it is not closed, for resume().
  SolutionSeries(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, bool resumable = false);
  /// Reopens the resumable temporary of a series that stopped, keeping its frames of steps
  /// ≤ last_step and removing those after it (written after the run's last checkpoint).
  /// Throws IoError when there is no such file or it cannot be read as a series of `mesh`.
  static std::unique_ptr<SolutionSeries> resume(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                                                long last_step);
  SolutionSeries(const SolutionSeries&) = delete;
  SolutionSeries& operator=(const SolutionSeries&) = delete;
  ~SolutionSeries();

  /// Appends a frame at step `step`, time `time`. Throws IoError, or InputError when a
  /// field's size is not the mesh's cell count or the field names change between frames.
  void add_frame(int step, double time, const Placement& placement, std::span<const CellField> fields,
                 FieldUnits units = FieldUnits::solver);
  /// Number of frames written so far.
  int frames() const { return static_cast<int>(steps_.size()); }
  /// Renames the file onto its target. Without close(), the temporary file is removed.
  void close();

  /// Names used inside the file for frame k (0-based).
  static std::string grid_name(int frame);
  static std::string solution_name(int frame);

 private:
  struct Reopen {};
  SolutionSeries(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, Reopen);
  void write_iterative_data(int fn);

  const mesh::UnstructuredMesh& mesh_;
  std::unique_ptr<AtomicOutput> out_;
  std::string shown_;
  std::vector<int> steps_;
  std::vector<double> times_;
  std::vector<std::string> field_names_;
};

}  // namespace dynstab::motion
