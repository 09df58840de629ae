// The solver stage's files: solution.cgns (mesh + cell-centred flow solution + wall
// pressure coefficient + restart state) and forces.csv (dynstab/load_history.hpp).
//
// solution.cgns: its layout is dynstab/solution_cgns.hpp; this header fills it from the
// solver's state: FlowSolution in SI with velocities in body axes, RestartState in the
// solver's units, ReferenceState and FlowEquationSet of the free stream in SI
// (flow_reference.hpp), Cp and p on the wall.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "dynstab/load_history.hpp"
#include "dynstab/mesh.hpp"
#include "dynstab/residual_history.hpp"
#include "dynstab/solution_cgns.hpp"
#include "dynstab/solver/field_precision.hpp"
#include "dynstab/solver/flow_reference.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

// The file's name and the names inside it (solution_cgns.hpp).
using io::descriptor_name;
using io::flow_solution_name;
using io::pressure_coefficient_name;
using io::restart_solution_name;
using io::solution_file;
using io::wall_base_name;
using io::wall_zone_name;

/// One cell-centred output field, values in the mesh's cell order.
struct CellField {
  std::string name;           // CGNS SIDS name: Density, VelocityX, Pressure, Mach, ...
  std::vector<double> values;
  std::array<float, 5> exponents{};  // SI exponents of mass, length, time, temperature, angle
  bool dimensional = true;
};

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

/// Writes solution.cgns (dynstab/solution_cgns.hpp) atomically, its FlowSolution in `flow_precision`,
/// with the GlobalConvergenceHistory of `convergence` when given. `mesh` is the mesh `fv`
/// was built from. Throws IoError.
void write_solution(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh,
                    const FvMesh& fv, const State& u, const FreeStream& fs, const Dimensional& dim,
                    const RigidFrame& frame, const SolutionInfo& info,
                    FieldPrecision flow_precision = FieldPrecision::real_double,
                    const io::ResidualHistory* convergence = nullptr);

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
