// Unit quaternion (paper Eqs. 2.20–2.21) against an independent Rodrigues rotation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "dynstab/errors.hpp"
#include "dynstab/quaternion.hpp"

namespace {

using dynstab::motion::Quaternion;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;

// Rodrigues: R = I + sin θ K + (1 − cos θ) K², K = [v]× for the unit axis v.
Matrix3d rodrigues(Vector3d v, double theta) {
  v.normalize();
  Matrix3d k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Matrix3d::Identity() + std::sin(theta) * k + (1 - std::cos(theta)) * k * k;
}

struct AxisAngle {
  Vector3d axis;
  double angle;
};

std::vector<AxisAngle> random_rotations(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<AxisAngle> out;
  for (int i = 0; i < n; ++i) out.push_back({Vector3d(u(gen), u(gen), u(gen)), 4.0 * pi * u(gen)});
  return out;
}

TEST(Quaternion, RotationMatrixAgreesWithRodrigues) {
  for (const auto& r : random_rotations(200, 1)) {
    const Matrix3d got = Quaternion::from_axis_angle(r.axis, r.angle).rotation_matrix();
    EXPECT_LT((got - rodrigues(r.axis, r.angle)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Quaternion, IsAnActiveRightHandedRotation) {
  // A quarter turn about +z takes +x to +y; about +y takes +z to +x; about +x takes +y to +z.
  const auto rz = Quaternion::from_axis_angle(Vector3d::UnitZ(), pi / 2);
  const auto ry = Quaternion::from_axis_angle(Vector3d::UnitY(), pi / 2);
  const auto rx = Quaternion::from_axis_angle(Vector3d::UnitX(), pi / 2);
  EXPECT_LT((rz.rotation_matrix() * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((ry.rotation_matrix() * Vector3d::UnitZ() - Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((rx.rotation_matrix() * Vector3d::UnitY() - Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(Quaternion, RotateAgreesWithItsMatrix) {
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const auto& r : random_rotations(100, 3)) {
    const auto q = Quaternion::from_axis_angle(r.axis, r.angle);
    const Vector3d v(u(gen), u(gen), u(gen));
    EXPECT_LT((q.rotate(v) - q.rotation_matrix() * v).norm(), 1e-14 * (1 + v.norm()));
  }
}

TEST(Quaternion, CompositionIsTheProductOfRotationMatrices) {
  const auto rs = random_rotations(100, 4);
  for (std::size_t i = 0; i + 1 < rs.size(); ++i) {
    const auto a = Quaternion::from_axis_angle(rs[i].axis, rs[i].angle);
    const auto b = Quaternion::from_axis_angle(rs[i + 1].axis, rs[i + 1].angle);
    const Matrix3d expected = rodrigues(rs[i].axis, rs[i].angle) * rodrigues(rs[i + 1].axis, rs[i + 1].angle);
    EXPECT_LT(((a * b).rotation_matrix() - expected).cwiseAbs().maxCoeff(), 1e-14);
    // The inverse is the conjugate.
    EXPECT_LT(((a * a.conjugate()).rotation_matrix() - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Quaternion, CompositionAboutOneAxisAddsTheAngles) {
  const Vector3d axis(0.3, -0.5, 0.8);
  const auto q = Quaternion::from_axis_angle(axis, 0.7) * Quaternion::from_axis_angle(axis, -1.9);
  EXPECT_LT((q.rotation_matrix() - rodrigues(axis, 0.7 - 1.9)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Quaternion, NormalisationGivesAUnitQuaternionAndAProperRotation) {
  const Quaternion raw{0.9, -2.0, 0.4, 1.3};
  const Quaternion q = raw.normalized();
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  const Matrix3d r = q.rotation_matrix();
  EXPECT_LT((r.transpose() * r - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  // Same rotation as the one Eq. 2.20 gives for its axis and angle.
  const double angle = 2 * std::acos(q.w);
  EXPECT_LT((r - rodrigues(q.vec(), angle)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW((Quaternion{0, 0, 0, 0}.normalized()), dynstab::CheckError);
}

TEST(Quaternion, PrintedEq221IsTransposedInItsXyPairOnly) {
  // Eq. 2.21 as printed (with the diagonal typos q1 → q1² repaired): a rotation about z
  // comes out passive (the transpose) and a rotation about y active; the header explains.
  auto printed = [](const Quaternion& q) {
    const double q0 = q.w, q1 = q.x, q2 = q.y, q3 = q.z;
    Matrix3d p;
    p << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 + q0 * q2),
        2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
        2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
    return p;
  };
  const auto qz = Quaternion::from_axis_angle(Vector3d::UnitZ(), 0.4);
  const auto qy = Quaternion::from_axis_angle(Vector3d::UnitY(), 0.4);
  EXPECT_LT((printed(qz) - rodrigues(Vector3d::UnitZ(), 0.4).transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((printed(qy) - rodrigues(Vector3d::UnitY(), 0.4)).cwiseAbs().maxCoeff(), 1e-15);
  const auto q = Quaternion::from_axis_angle(Vector3d(1, 1, 1), 1.0);
  const Matrix3d p = printed(q);
  EXPECT_GT((p.transpose() * p - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-2);  // not orthogonal
}

TEST(Quaternion, IntegrationOfAConstantBodyRateIsExact) {
  const Vector3d omega(0.3, -0.7, 0.2);
  const auto q0 = Quaternion::from_axis_angle(Vector3d(1, 2, 3), 0.5);
  const double dt = 0.01;
  const int n = 1000;
  Quaternion q = q0;
  for (int i = 0; i < n; ++i) q = dynstab::motion::integrate_body_rate(q, omega, dt);
  // A constant body rate: R(t) = R(0) · exp(t [ω]×).
  const Matrix3d expected = q0.rotation_matrix() * rodrigues(omega, omega.norm() * n * dt);
  EXPECT_LT((q.rotation_matrix() - expected).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Quaternion, BodyRateIntegrationMatchesTheFiniteDifferenceDefinition) {
  // Rᵀ dR/dt = [ω_body]× over one small step.
  const Vector3d omega(-0.4, 0.25, 0.9);
  const auto q = Quaternion::from_axis_angle(Vector3d(-1, 0.5, 2), 1.2);
  const double h = 1e-6;
  const Matrix3d rp = dynstab::motion::integrate_body_rate(q, omega, h).rotation_matrix();
  const Matrix3d rm = dynstab::motion::integrate_body_rate(q, omega, -h).rotation_matrix();
  const Matrix3d w = q.rotation_matrix().transpose() * (rp - rm) / (2 * h);
  EXPECT_LT((w - dynstab::motion::skew(omega)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Quaternion, BodyReturnsToItsStartAfterWholePeriods) {
  const Vector3d omega = 2.0 * Vector3d(0.2, -0.6, 0.3).normalized();  // period π
  const auto q0 = Quaternion::from_axis_angle(Vector3d(0.1, 0.2, -1), 0.8);
  const int steps_per_period = 777;
  const double dt = pi / steps_per_period;
  Quaternion q = q0;
  for (int i = 0; i < 3 * steps_per_period; ++i) q = dynstab::motion::integrate_body_rate(q, omega, dt);
  EXPECT_LT((q.rotation_matrix() - q0.rotation_matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Quaternion, SkewMatrixIsTheCrossProduct) {
  const Vector3d v(1.5, -2, 0.25), u(-0.3, 0.7, 4);
  EXPECT_LT((dynstab::motion::skew(v) * u - v.cross(u)).norm(), 1e-15);
}

}  // namespace
