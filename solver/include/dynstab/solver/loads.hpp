// Pressure loads on the wall patches and their coefficients (docs/design.md §4, README Conventions).
//
// The wall pressure is the owner cell's (zero-gradient wall, Table 2.1). With S_f pointing
// out of the fluid (into the body), per wall face
//   F_f = (p − p∞) S_f,   M_f = (p − p∞)(G_f − r_cg × S_f) = ∫_f (r − r_cg) × (p − p∞) n dA,
// exact for a uniform pressure on the triangulated face, in body axes (the inertial loads
// are R·F, R·M). Coefficients in standard aero body axes about the CG, reference area
// S = πD²/4 and length D, q∞ = ½ρ∞V² = ½M²:
//   CA = Fx/(q∞S), CY = Fy/(q∞S), CN = Fz/(q∞S),
//   Cl = −Mx/(q∞SD), Cm = My/(q∞SD), Cn = −Mz/(q∞SD).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

struct LoadReference {
  Eigen::Vector3d cg_body = Eigen::Vector3d::Zero();  // moment reference, body frame, D
  double area = std::numbers::pi / 4.0;               // πD²/4 in D²
  double length = 1.0;                                // D
};

/// CA, CY, CN, Cl, Cm, Cn (the order of loads::coefficient_names).
using Coefficients = std::array<double, 6>;

struct PatchLoads {
  std::string family;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // body axes, ρ∞c∞²D²
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about the CG, body axes, ρ∞c∞²D³
  Coefficients coefficients{};
};

struct Loads {
  PatchLoads total;                // family "total"
  std::vector<PatchLoads> patches;  // the wall patches, in mesh order
};

/// Body-axis force and moment to coefficients (conventions above).
Coefficients load_coefficients(const Eigen::Vector3d& force, const Eigen::Vector3d& moment,
                               double dynamic_pressure, const LoadReference& ref);

/// Integrates the wall pressure of state u. Deterministic (serial over wall faces).
Loads integrate_loads(const FvMesh& mesh, const State& u, const FreeStream& free_stream,
                      const LoadReference& ref);
/// The same over the first faces_of_patch[k] faces of each patch k (all of a patch past the
/// list's end): the faces of a mesh part's own cells (mesh::MeshPart::own_patch_faces).
Loads integrate_loads(const FvMesh& mesh, const State& u, const FreeStream& free_stream, const LoadReference& ref,
                      std::span<const index_t> faces_of_patch);

}  // namespace dynstab::solver
