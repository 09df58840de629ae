// What the fields of a solution file refer to: the free stream, the SI scales (if the
// fields are SI) and the axes of the velocity fields; the solution files write it as their
// ReferenceState and FlowEquationSet (dynstab/cgns_nodes.hpp).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "dynstab/cgns_nodes.hpp"
#include "dynstab/solver/gas.hpp"

namespace dynstab::solver {

/// The axes of a file's VelocityX/Y/Z (and of the reference state's).
using io::VelocityAxes;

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

  /// The reference quantities in the fields' units: SI with a Dimensional, else the
  /// solver's (ρ∞ = 1, c∞ = 1, p∞ = 1/γ, T∞ = 1, D = 1).
  io::ReferenceValues values() const;
};

}  // namespace dynstab::solver
