// Unit quaternion for the attitude of the rigid body (paper §2.4, Eqs. 2.20–2.21).
//
// Convention: an ACTIVE rotation from the body (mesh) frame to the inertial frame,
//   r_inertial − r_cg = R(q) · (r_body − r_cg),      q = (q0, q1, q2, q3) = (w, x, y, z),
// Hamilton product, so R(a ⊗ b) = R(a) · R(b) (first b, then a). For a rotation by θ about
// the unit axis v (right-handed), Eq. 2.20: q = (cos θ/2, v sin θ/2).
//
//        | q0²+q1²−q2²−q3²   2(q1q2 − q0q3)    2(q1q3 + q0q2)  |
//   R =  | 2(q1q2 + q0q3)    q0²−q1²+q2²−q3²   2(q2q3 − q0q1)  |
//        | 2(q1q3 − q0q2)    2(q2q3 + q0q1)    q0²−q1²−q2²+q3² |
//
// Eq. 2.21 as printed differs from this: its diagonal has "q1" for "q1²" (typos), and its
// (1,2)/(2,1) entries are swapped (2(q1q2 + q0q3) above the diagonal), i.e. that pair is
// the transposed (passive) pattern while the other off-diagonal pairs are active; the
// printed matrix is not orthogonal in general. The matrix above is the orthogonal one that
// agrees with the Rodrigues formula R = I + sin θ [v]× + (1 − cos θ)[v]×² (tests hold it).
//
// The body angular velocity ω_body is defined by Rᵀ dR/dt = [ω_body]×, i.e.
// dq/dt = ½ q ⊗ (0, ω_body).
#pragma once

#include <Eigen/Core>

namespace dynstab::motion {

struct Quaternion {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;  // q0, q1, q2, q3 of Eq. 2.20

  static Quaternion identity() { return {}; }
  /// Rotation by `angle` (radians, right-handed) about `axis` (need not be unit; a zero
  /// axis gives the identity), Eq. 2.20.
  static Quaternion from_axis_angle(const Eigen::Vector3d& axis, double angle);
  /// exp(½ θ) of a rotation vector θ = angle·axis: the rotation by |θ| about θ/|θ|.
  static Quaternion from_rotation_vector(const Eigen::Vector3d& theta);

  double norm() const;
  /// q/|q|; throws CheckError for a zero quaternion.
  Quaternion normalized() const;
  Quaternion conjugate() const { return {w, -x, -y, -z}; }
  /// Vector part (q1, q2, q3).
  Eigen::Vector3d vec() const { return {x, y, z}; }

  /// Rotation matrix (body → inertial) of a unit quaternion; see the header comment.
  Eigen::Matrix3d rotation_matrix() const;
  /// R(q)·v, without forming R.
  Eigen::Vector3d rotate(const Eigen::Vector3d& v) const;
};

/// Hamilton product: R(a ⊗ b) = R(a)·R(b).
Quaternion operator*(const Quaternion& a, const Quaternion& b);

/// Attitude after a step dt at the constant body rate ω_body:
///   q(t + dt) = q(t) ⊗ exp(½ ω_body dt)  (exact for a constant body rate; renormalised).
Quaternion integrate_body_rate(const Quaternion& q, const Eigen::Vector3d& omega_body, double dt);

/// Skew matrix [v]× with [v]× u = v × u.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace dynstab::motion
