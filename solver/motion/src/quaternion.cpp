// Unit quaternion algebra (paper Eqs. 2.20–2.21; convention in dynstab/quaternion.hpp).
#include "dynstab/quaternion.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "dynstab/errors.hpp"

namespace dynstab::motion {

Quaternion Quaternion::from_axis_angle(const Eigen::Vector3d& axis, double angle) {
  const double n = axis.norm();
  if (n == 0.0) return identity();
  const double s = std::sin(0.5 * angle) / n;
  return {std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z()};
}

Quaternion Quaternion::from_rotation_vector(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle == 0.0) return identity();
  return from_axis_angle(theta / angle, angle);
}

double Quaternion::norm() const { return std::sqrt(w * w + x * x + y * y + z * z); }

Quaternion Quaternion::normalized() const {
  const double n = norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw CheckError("quaternion: cannot normalise a quaternion of norm " + std::to_string(n));
  return {w / n, x / n, y / n, z / n};
}

Eigen::Matrix3d Quaternion::rotation_matrix() const {
  const double q0 = w, q1 = x, q2 = y, q3 = z;
  Eigen::Matrix3d r;
  r << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2),
      2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
      2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  return r;
}

Eigen::Vector3d Quaternion::rotate(const Eigen::Vector3d& v) const {
  // v' = v + 2 u × (u × v + w v), u = vector part (unit q).
  const Eigen::Vector3d u = vec();
  return v + 2.0 * u.cross(u.cross(v) + w * v);
}

Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quaternion integrate_body_rate(const Quaternion& q, const Eigen::Vector3d& omega_body, double dt) {
  return (q * Quaternion::from_rotation_vector(omega_body * dt)).normalized();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace dynstab::motion
