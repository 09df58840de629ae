// solution.cgns, the solver stage's solution file: the mesh, the cell-centred flow solution,
// the wall pressure coefficient and the restart state. The solver says what the arrays are
// (SolutionContents); this header is their one CGNS form.
//
// solution.cgns, written atomically:
//   /dynstab (Base_t 3-D)         the mesh exactly as mesh::write_cgns writes it, plus
//     fluid/FlowSolution          CellCenter, dimensional SI: Density [kg/m³], VelocityX/Y/Z
//                                 [m/s, body axes: the axes of the grid coordinates],
//                                 Pressure [Pa], Temperature [K]; Mach [-]; RealSingle or
//                                 RealDouble (for viewing: FieldPrecision)
//     fluid/RestartState          CellCenter, non-dimensional conservative state (ρ∞ = 1,
//                                 c∞ = 1): Density, MomentumX/Y/Z (inertial axes),
//                                 EnergyStagnationDensity, RealDouble — read back bitwise on
//                                 restart
//     ReferenceState              the free stream in SI, D, πD²/4, q∞ (cgns_nodes.hpp)
//     FlowEquationSet             3-D Euler, ideal gas of ratio γ (cgns_nodes.hpp)
//     GlobalConvergenceHistory    the solve's ResidualHistory, when one is given (cgns_nodes.hpp)
//     dynstab_solver (Descriptor) "step=… time=… mach=… alpha_deg=… phi_deg=… gamma=…"
//   /wall (Base_t, cell dim 2)    one zone "wall" of the wall patches' faces (a section per
//     wall/FlowSolution           patch, named by family), CellCenter: CoefPressure
//                                 Cp = (p − p∞)/q∞ and Pressure [Pa]
//     ReferenceState              as the first base's
// VTK's CGNS reader (ParaView) shows the fluid zone with its patches and the wall zone
// with Cp as two blocks.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dynstab/cgns_nodes.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/residual_history.hpp"

namespace dynstab::io {

inline constexpr const char* solution_file = "solution.cgns";
inline constexpr const char* flow_solution_name = "FlowSolution";
inline constexpr const char* restart_solution_name = "RestartState";
inline constexpr const char* wall_base_name = "wall";
inline constexpr const char* wall_zone_name = "wall";
inline constexpr const char* descriptor_name = "dynstab_solver";
inline constexpr const char* pressure_coefficient_name = "CoefPressure";  // wall zone field
/// The fields of RestartState, in this order.
inline constexpr std::array<const char*, 5> restart_field_names = {"Density", "MomentumX", "MomentumY", "MomentumZ",
                                                                   "EnergyStagnationDensity"};

/// What solution.cgns holds, every field in the mesh's cell order.
struct SolutionContents {
  std::vector<CellField> flow;  // SI, the FlowSolution
  FieldPrecision flow_precision = FieldPrecision::real_double;
  std::vector<CellField> restart;  // solver units, RestartState (restart_field_names)
  std::string descriptor;          // the text of the dynstab_solver Descriptor
  ReferenceValues reference;
  const ResidualHistory* convergence = nullptr;  // none: no GlobalConvergenceHistory
  // SI fields of the wall base, one value per wall face (patch after patch); none: no
  // wall base (nor when the mesh has no wall).
  std::vector<CellField> wall;
};

/// Writes solution.cgns (layout above) atomically. Throws IoError.
void write_solution_cgns(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                         const SolutionContents& contents);

/// The RestartState of a solution file, in the file's (the mesh's) cell order.
struct RestartState {
  std::array<std::vector<double>, 5> fields;  // restart_field_names
  std::optional<std::string> descriptor;      // the dynstab_solver Descriptor's text, when asked for
};

/// Reads the RestartState of a file written by write_solution_cgns, checking that its zone
/// has `n_cells` cells, and with `with_descriptor` the Descriptor's text. Throws IoError
/// naming the file and what is missing or does not match.
RestartState read_restart_state(const std::filesystem::path& path, mesh::index_t n_cells, bool with_descriptor);

}  // namespace dynstab::io
