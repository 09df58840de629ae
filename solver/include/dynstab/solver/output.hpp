// The solver stage's files: solution.cgns (mesh + cell-centred flow solution + wall
// pressure coefficient + restart state) and forces.csv (dynstab/load_history.hpp).
//
// solution.cgns, written atomically:
//   /dynstab (Base_t 3-D)         the mesh exactly as mesh::write_cgns writes it, plus
//     fluid/FlowSolution          CellCenter, dimensional SI: Density [kg/m³], VelocityX/Y/Z
//                                 [m/s, body axes: the axes of the grid coordinates],
//                                 Pressure [Pa], Temperature [K]; Mach [-]; RealSingle or
//                                 RealDouble (for viewing: field_precision.hpp)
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

#include <filesystem>
#include <string>
#include <vector>

#include "dynstab/load_history.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/solver/cgns_nodes.hpp"
#include "dynstab/solver/field_precision.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/residual_history.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

inline constexpr const char* solution_file = "solution.cgns";
inline constexpr const char* flow_solution_name = "FlowSolution";
inline constexpr const char* restart_solution_name = "RestartState";
inline constexpr const char* wall_base_name = "wall";
inline constexpr const char* wall_zone_name = "wall";
inline constexpr const char* descriptor_name = "dynstab_solver";
inline constexpr const char* pressure_coefficient_name = "CoefPressure";  // wall zone field

/// Density, VelocityX/Y/Z (body axes, or inertial with `inertial_velocity`), Pressure,
/// Temperature (SI, scaled by `dim`) and Mach, in mesh cell order.
std::vector<CellField> flow_fields(const FvMesh& mesh, const State& u, const FreeStream& fs,
                                   const Dimensional& dim, const RigidFrame& frame,
                                   bool inertial_velocity = false);

/// Pressure coefficient (p − p∞)/q∞ on every wall face, patch after patch (the order of
/// the wall zone's elements), from the owner cells (zero-gradient wall).
std::vector<double> wall_pressure_coefficient(const FvMesh& mesh, const State& u, const FreeStream& fs);

/// What a solution file records besides the fields.
struct SolutionInfo {
  long step = 0;
  double time = 0.0;
  double mach = 0.0, alpha_deg = 0.0, phi_deg = 0.0, gamma = 1.4;
};

/// Writes solution.cgns (layout above) atomically, its FlowSolution in `flow_precision`,
/// with the GlobalConvergenceHistory of `convergence` when given. `mesh` is the mesh `fv`
/// was built from. Throws IoError.
void write_solution(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                    const FvMesh& fv, const State& u, const FreeStream& fs, const Dimensional& dim,
                    const RigidFrame& frame, const SolutionInfo& info,
                    FieldPrecision flow_precision = FieldPrecision::real_double,
                    const ResidualHistory* convergence = nullptr);

/// Reads the RestartState of a solution written by write_solution for the same mesh, in
/// the FvMesh's cell order. Throws IoError naming the file and what is missing or does not
/// match (the cell count).
State read_solution(const std::filesystem::path& path, const FvMesh& fv, SolutionInfo* info = nullptr);

// forces.csv: an io::LoadHistory (dynstab/load_history.hpp), filled from the solver's types.

/// The families of `mesh`'s wall patches in mesh order: the per-patch column groups.
std::vector<std::string> wall_families(const FvMesh& mesh);

/// Appends the row of one step to `history` (make_load_history(wall_families(mesh), 0));
/// `loads.patches` must be the wall patches in order. Throws InputError when their count is
/// not the history's.
void append_loads(io::LoadHistory& history, long step, double time, double alpha_deg, double phi_deg,
                  double p_star, double q_star, double r_star, const Loads& loads);

}  // namespace dynstab::solver
