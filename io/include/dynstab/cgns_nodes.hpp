// What the CGNS nodes of the solution files (solution.cgns, solution_cgns.hpp; the motion
// time series, series_cgns.hpp) are made of, as plain numbers and arrays that the solver
// fills; the io library writes them:
//
//   ReferenceState        the free stream and the reference quantities of the coefficients,
//                         in the units of the file's FlowSolution (ReferenceValues):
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
//                         column of residuals.csv (residual_history.hpp), Iterations = its rows.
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
#include <utility>
#include <vector>

#include "dynstab/mesh.hpp"

namespace dynstab::io {

/// How an output's viewing arrays are stored: CGNS RealSingle or RealDouble. Fields for
/// viewing may be single (7 significant digits; VTK renders in float anyway); a state that
/// is read back is always double, bit for bit.
enum class FieldPrecision { real_single, real_double };

/// Units of a FlowSolution: SI (DataClass Dimensional, DimensionalUnits kg m s K rad) or
/// the solver's (NormalizedByUnknownDimensional: ρ∞ = c∞ = 1, lengths in D).
enum class FieldUnits { solver, si };

/// SI exponents of mass, length, time, temperature, angle (DimensionalExponents).
using Exponents = std::array<float, 5>;

/// One cell-centred field, values in the order of the zone's cells (the mesh's cells, or
/// the wall faces in the order the writer says).
struct CellField {
  CellField(std::string name_, std::span<const double> values_, std::optional<Exponents> exponents_ = std::nullopt)
      : name(std::move(name_)), values(values_), exponents(exponents_) {}

  std::string name;  // CGNS SIDS name where there is one: Density, VelocityX, Pressure, ...
  std::span<const double> values;
  std::optional<Exponents> exponents;  // none: a NondimensionalParameter (Mach)
};

/// The axes of a file's VelocityX/Y/Z (and of the reference state's).
enum class VelocityAxes { body, inertial };

/// The values of ReferenceState and FlowEquationSet, in the units of the file's fields.
struct ReferenceValues {
  bool dimensional = false;  // SI; else the solver's units
  VelocityAxes axes = VelocityAxes::inertial;
  double mach = 0.0;
  double density = 1.0, pressure = 0.0, temperature = 1.0;
  double sound_speed = 1.0, velocity_magnitude = 0.0;
  std::array<double, 3> velocity{0.0, 0.0, 0.0};  // free stream in `axes`
  double length = 1.0;                            // D: LengthReference, Coef_Length
  double area = 0.0;                              // Coef_Area, πD²/4
  double dynamic_pressure = 0.0;                  // Coef_PressureDynamic, q∞
  double gamma = 1.4;                             // SpecificHeatRatio
  double gas_constant = 1.0 / 1.4;                // IdealGasConstant
};

/// Names of the convergence arrays, one per residuals.csv column, in its order (density,
/// x_momentum, y_momentum, z_momentum, energy, cfl, load_change), and of the group that holds
/// the two without a CGNS identifier (the iteration numbers and the Courant number).
inline constexpr const char* convergence_residual_names[5] = {"RSDMassRMS", "RSDMomentumXRMS", "RSDMomentumYRMS",
                                                              "RSDMomentumZRMS", "RSDEnergyRMS"};
inline constexpr const char* convergence_load_change_name = "CHGLoadCoefficientsMax";
inline constexpr const char* convergence_iteration_data_name = "IterationData";
inline constexpr const char* convergence_iteration_values_name = "IterationValues";
inline constexpr const char* convergence_cfl_name = "CourantNumber";

/// The wall patches' faces as a surface: the zone of the wall base.
struct WallSurface {
  struct Section {
    std::string name;                    // the patch's family; its triangles "<family>_TRI_3"
    bool quad = true;                    // QUAD_4, else TRI_3
    std::vector<mesh::index_t> connectivity;  // 1-based wall-zone nodes, 4 or 3 per face
  };
  std::vector<mesh::index_t> nodes;      // the mesh node of each wall-zone node
  std::vector<Section> sections;         // per wall patch in mesh order: quads, then triangles
  std::vector<std::size_t> wall_face;    // per element, its index in the wall face order
                                         // (the wall patches' faces, patch after patch)

  std::size_t n_elements() const { return wall_face.size(); }
  /// Values given per wall face (patch after patch), in element order.
  std::vector<double> in_element_order(std::span<const double> per_wall_face) const;
  /// The wall nodes' coordinates [3][nodes] from the mesh's node coordinates.
  std::array<std::vector<double>, 3> coordinates(std::span<const double> x, std::span<const double> y,
                                                 std::span<const double> z) const;
};

/// The wall surface of `mesh` (empty when it has no wall patch).
WallSurface wall_surface(const mesh::UnstructuredMesh& mesh);

}  // namespace dynstab::io
