// The rigid-body motion of the mesh as the residual sees it (paper §2.4, Eqs. 2.16–2.19).
//
// All metrics stay in the body frame (fixed); the state's velocity is kept in inertial
// components. A body point r (body frame) moves with the grid velocity, in body axes,
//   Rᵀ U_s(r) = Rᵀ v_cg + ω_body × (r − r_cg) = v_o + ω_body × r,
//   v_o = Rᵀ v_cg − ω_body × r_cg   (velocity of the body-frame origin, body axes),
// so the volume swept by face f per unit time is, exactly for the triangulated face,
//   φ_s,f = ∫_f U_s·n dA = v_o·S_f + ω_body·G_f,   G_f = ∫_f r × n dA   (FvMesh::g*),
// and Σ_f φ_s,f = 0 over every closed cell: the rigid-motion GCL (Eq. 2.19, volumes fixed).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dynstab::solver {

struct RigidFrame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();               // body → inertial
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();          // rad per D/c∞, body axes
  Eigen::Vector3d cg_velocity_inertial = Eigen::Vector3d::Zero();  // c∞, inertial axes
  Eigen::Vector3d cg_body = Eigen::Vector3d::Zero();             // CG in the body frame, D

  /// A body held at a fixed attitude: R = R_y(α)·R_x(−φ) (angles in radians), no motion.
  /// R_y(α) pitches the nose (−x) up, so the free stream (M, 0, 0) seen in the body frame
  /// is M(cos α, 0, sin α) at φ = 0; R_x(−φ) rolls right-handed about the forward axis −x
  /// (the composition of dynstab/motion.hpp).
  static RigidFrame attitude(double alpha, double phi, const Eigen::Vector3d& cg_body);

  /// v_o = Rᵀ v_cg − ω_body × r_cg: the velocity of the body-frame origin in body axes.
  Eigen::Vector3d origin_velocity_body() const {
    return R.transpose() * cg_velocity_inertial - omega_body.cross(cg_body);
  }
  bool moving() const { return omega_body.squaredNorm() > 0.0 || cg_velocity_inertial.squaredNorm() > 0.0; }
};

inline RigidFrame RigidFrame::attitude(double alpha, double phi, const Eigen::Vector3d& cg) {
  RigidFrame f;
  f.R = (Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  f.cg_body = cg;
  return f;
}

}  // namespace dynstab::solver
