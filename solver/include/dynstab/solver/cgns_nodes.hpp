// CGNS nodes that the solver's files share (solution.cgns, dynstab/solver/output.hpp; the
// motion time series, dynstab/solution_series.hpp), written once here:
//
//   ReferenceState        the free stream and the reference quantities of the coefficients,
//                         in the units of the file's FlowSolution (FlowReference):
//                         Mach; Density, Pressure, Temperature, VelocitySound,
//                         VelocityMagnitude, VelocityX/Y/Z (in the axes of the file's
//                         velocity fields); LengthReference = Coef_Length = D; Coef_Area =
//                         πD²/4; Coef_PressureDynamic = q∞. SI (DataClass Dimensional,
//                         DimensionalUnits kg m s K rad) when the fields are, else the
//                         solver's units (NormalizedByUnknownDimensional: ρ∞ = 1, c∞ = 1,
//                         p∞ = 1/γ, T∞ = 1, D = 1). ReferenceStateDescription says which.
//   FlowEquationSet       EquationDimension 3, GoverningEquations Euler, GasModel Ideal with
//                         SpecificHeatRatio γ and IdealGasConstant R (J/(kg K), or 1/γ in
//                         the solver's units).
//   GlobalConvergenceHistory  (ConvergenceHistory_t) a ResidualHistory: one array per
//                         column of residuals.csv (below), Iterations = its rows.
//   the wall base         the wall patches' faces as a 2-D base (WallSurface).
//
// Every array carries its DataClass or DimensionalExponents, so that `cgnscheck -w3`
// passes without a warning: names outside the CGNS data-name identifiers are only used
// where the standard allows them (RSD…/CHG… convergence arrays, UserDefinedData_t).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dynstab/mesh.hpp"
#include "dynstab/solver/field_precision.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/residual_history.hpp"

namespace dynstab::mesh {
class CgnsFile;
}

namespace dynstab::solver {

/// The axes of a file's VelocityX/Y/Z (and of the reference state's).
enum class VelocityAxes { body, inertial };

/// What the fields of a solution file refer to.
struct FlowReference {
  FreeStream free_stream;
  std::optional<Dimensional> dimensional;  // the fields are SI, scaled by it; none: the solver's units
  Vec3 velocity{0.0, 0.0, 0.0};            // free-stream velocity in `axes`, in c∞
  VelocityAxes axes = VelocityAxes::inertial;

  /// Fields in body axes at rotation R (body → inertial): the free stream Rᵀ(M, 0, 0).
  static FlowReference in_body_axes(const FreeStream& fs, const std::optional<Dimensional>& dim,
                                    const Eigen::Matrix3d& R);
  /// Fields in inertial axes: the free stream (M, 0, 0).
  static FlowReference in_inertial_axes(const FreeStream& fs, const std::optional<Dimensional>& dim);
};

/// Writes ReferenceState under base `base` (layout above). Throws IoError.
void write_reference_state(const mesh::CgnsFile& f, int base, const FlowReference& reference);
/// Writes FlowEquationSet under base `base` (layout above). Throws IoError.
void write_flow_equation_set(const mesh::CgnsFile& f, int base, const FlowReference& reference);

/// Names of the convergence arrays, one per residuals.csv column, in its order (density,
/// x_momentum, y_momentum, z_momentum, energy, cfl, load_change), and of the group that holds
/// the two without a CGNS identifier (the iteration numbers and the Courant number).
inline constexpr const char* convergence_residual_names[5] = {"RSDMassRMS", "RSDMomentumXRMS", "RSDMomentumYRMS",
                                                              "RSDMomentumZRMS", "RSDEnergyRMS"};
inline constexpr const char* convergence_load_change_name = "CHGLoadCoefficientsMax";
inline constexpr const char* convergence_iteration_data_name = "IterationData";
inline constexpr const char* convergence_iteration_values_name = "IterationValues";
inline constexpr const char* convergence_cfl_name = "CourantNumber";

/// Writes `history` as the GlobalConvergenceHistory of base `base`: Iterations = its rows,
/// NormDefinitions, RSD… arrays of the five residuals and CHGLoadCoefficientsMax, and
/// IterationData (UserDefinedData_t) with IterationValues (Integer) and CourantNumber; all
/// RealDouble, NondimensionalParameter. CGNS arrays cannot be empty where a row has no
/// value: a gap in a column that has values elsewhere is NaN, and a column without any value
/// (a method that does not have it) is not written. Nothing is written for a history
/// without rows. Throws IoError.
void write_convergence_history(const mesh::CgnsFile& f, int base, const ResidualHistory& history);

/// The wall patches' faces as a surface: the zone of the wall base.
struct WallSurface {
  struct Section {
    std::string name;                    // the patch's family; its triangles "<family>_TRI_3"
    bool quad = true;                    // QUAD_4, else TRI_3
    std::vector<mesh::index_t> connectivity;  // 1-based wall-zone nodes, 4 or 3 per face
  };
  std::vector<mesh::index_t> nodes;      // the mesh node of each wall-zone node
  std::vector<Section> sections;         // per wall patch in mesh order: quads, then triangles
  std::vector<std::size_t> wall_face;    // per element, its index in the wall face order of
                                         // wall_pressure_coefficient (patch after patch)

  std::size_t n_elements() const { return wall_face.size(); }
  /// Values given per wall face (wall_pressure_coefficient's order), in element order.
  std::vector<double> in_element_order(std::span<const double> per_wall_face) const;
  /// The wall nodes' coordinates [3][nodes] from the mesh's node coordinates.
  std::array<std::vector<double>, 3> coordinates(std::span<const double> x, std::span<const double> y,
                                                 std::span<const double> z) const;
};

/// The wall surface of `mesh` (empty when it has no wall patch).
WallSurface wall_surface(const mesh::UnstructuredMesh& mesh);

/// Writes the wall base (CellDimension 2) `name` with one zone `zone_name`: the wall nodes
/// at the mesh's coordinates (RealDouble, lengths in D) and a section per entry of
/// wall.sections. Returns the base's index (its zone is zone 1). Throws IoError.
int write_wall_base(const mesh::CgnsFile& f, const char* name, const char* zone_name, const WallSurface& wall,
                    const mesh::UnstructuredMesh& mesh);

/// One cell-centred output field, values in the order of the zone's cells (the input
/// mesh's, or the wall zone's elements).
struct CellField {
  std::string name;           // CGNS SIDS name: Density, VelocityX, Pressure, Mach, ...
  std::vector<double> values;
  std::array<float, 5> exponents{};  // SI exponents of mass, length, time, temperature, angle
  bool dimensional = true;
};

/// Writes FlowSolution_t `solution_name` (CellCenter) of zone `zone`: with `dimensional`,
/// DataClass Dimensional and DimensionalUnits kg m s K rad, else NormalizedByUnknownDimensional;
/// each field in `precision` with its DimensionalExponents, or NondimensionalParameter
/// where the field is not dimensional. Throws IoError.
void write_cell_fields(const mesh::CgnsFile& f, int base, int zone, const char* solution_name,
                       const std::vector<CellField>& fields, bool dimensional,
                       FieldPrecision precision = FieldPrecision::real_double);

}  // namespace dynstab::solver
