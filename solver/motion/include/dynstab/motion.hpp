// Prescribed rigid-body motions of the projectile (paper Chapter 3, docs/design.md §5).
//
// Every motion is a pitch angle α(t) and a roll angle φ(t), each of the form
//   a(t) = a0 + ȧ·t + A·sin(ω t)                 (kinematics::AngleSchedule)
// composed into the attitude (body → inertial, active, quaternion convention in
// dynstab/quaternion.hpp) in this order — first the roll about the body axis, then the
// incidence:
//   R(t) = R_y(α(t)) · R_x(−φ(t)).
// R_y(α) pitches the nose (−x) up: the free stream V e_x seen in the body frame is then
// Rᵀ V e_x = V(cos α, 0, sin α) at φ = 0, as in README "Conventions". R_x(−φ) rolls the body
// right-handed about its forward axis −x, so a roll at α ≠ 0 turns the body about its own
// (inclined) axis: rolling at incidence, the body axis stays fixed in space.
// Body angular velocity, Rᵀ dR/dt = [ω_body]×:
//   ω_body = α̇ (0, cos φ, sin φ) − φ̇ e_x,
// so p = −ω_x = φ̇, q = ω_y = α̇ cos φ, r = −ω_z = −α̇ sin φ (kinematics::body_rates).
// α(t), φ(t), the rates and their non-dimensional forms (time in D/c∞, V = M∞, ω = 2kM∞,
// q = 2q*M∞, p = 2p*M∞; Eqs. 3.1–3.2, 3.10–3.15) are those of dynstab/kinematics.hpp, the
// one description the runs and the post-processing share; this header places the mesh.
// The CG is fixed in the inertial frame; at t = 0 each motion is at its initial attitude,
// where the steady solution it starts from is computed.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dynstab/case_file.hpp"
#include "dynstab/case_schema.hpp"
#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/method.hpp"
#include "dynstab/kinematics.hpp"
#include "dynstab/quaternion.hpp"
#include "dynstab/solution_series.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::motion {

using kinematics::AngleSchedule;  // radians, radians per unit time, t0 = 0
using kinematics::MotionType;
using kinematics::motion_type_name;

/// The body's kinematic state at one instant.
struct Attitude {
  double t = 0.0;                  // D/c∞
  Quaternion q;                    // body → inertial
  Eigen::Matrix3d R;               // = q.rotation_matrix()
  Eigen::Vector3d omega_body;      // body angular velocity in body axes, rad per D/c∞
  double alpha = 0.0;              // pitch angle (incidence), rad
  double phi = 0.0;                // roll angle, rad
  double p_star = 0.0, q_star = 0.0, r_star = 0.0;  // rates × D/(2V)
};

/// A prescribed motion at a given free-stream speed V = M∞ (units of c∞).
class Motion {
 public:
  Motion(std::string name, AngleSchedule pitch, AngleSchedule roll, double speed, double duration);
  Motion(std::string name, const kinematics::PrescribedMotion& motion);

  /// Attitude at time t (closed form, no integration error).
  Attitude at(double t) const;
  Attitude initial() const { return at(0.0); }

  const std::string& name() const { return name_; }
  const AngleSchedule& pitch() const { return prescribed_.pitch; }
  const AngleSchedule& roll() const { return prescribed_.roll; }
  double speed() const { return prescribed_.speed; }
  /// Length of the run in D/c∞ (whole periods, or the time to travel the angle).
  double duration() const { return prescribed_.duration; }
  /// α(t), φ(t) and the rates, without the mesh placement.
  const kinematics::PrescribedMotion& prescribed() const { return prescribed_; }

 private:
  std::string name_;
  kinematics::PrescribedMotion prescribed_;
};

/// Rotation by angle (rad) about body x, y: R_x, R_y as quaternions (active).
Quaternion rotation_x(double angle);
Quaternion rotation_y(double angle);
/// The attitude composition of this header: R_y(α)·R_x(−φ).
Quaternion attitude_quaternion(double alpha, double phi);

// ---- case-file configuration ([motion]) -------------------------------------------

/// `type = "harmonic_pitch"`: α = α0 + αA sin(ωt), k = ωD/(2V) (Eqs. 3.1–3.2).
/// A non-zero `roll_rate` p* rolls the body at the same time (a composed motion).
struct HarmonicPitchConfig {
  double alpha0_deg = 0.0;         // mean incidence
  double amplitude_deg = 1.0;      // αA, > 0
  double reduced_frequency = 0.1;  // k, > 0
  double periods = 3.0;            // > 0
  double phi_deg = 0.0;            // roll attitude at t = 0
  double roll_rate = 0.0;          // p*, optional
};

/// `type = "constant_pitch_rate"` (CPRM): α from alpha_start to alpha_end at q* (Eqs.
/// 3.10–3.13); `rate` is one q* or a list (one run each; Eq. 3.13 takes two). The sign of
/// every rate must be that of alpha_end − alpha_start.
struct ConstantPitchRateConfig {
  double alpha_start_deg = 2.0;
  double alpha_end_deg = 0.0;
  std::vector<double> rates{-0.002, -0.003};  // q* (Table 4.8)
  double phi_deg = 0.0;
};

/// `type = "constant_roll_rate"` (CRRM): roll through roll_angle at p* at incidence α
/// (Eqs. 3.14–3.17); `rate` one p* or a list. At α ≠ 0 this is rolling at incidence.
struct ConstantRollRateConfig {
  double alpha_deg = 0.0;
  double roll_angle_deg = 30.0;            // angle travelled, > 0 (Table 4.10)
  double phi_start_deg = 0.0;
  std::vector<double> rates{0.005, 0.01};  // p* (Table 4.10), each ≠ 0
};

/// One named motion of the case file: [motion] with a `type`, or each [motion.<name>].
struct MotionConfig {
  std::string name = "harmonic_pitch";  // names the run's output folder
  std::variant<HarmonicPitchConfig, ConstantPitchRateConfig, ConstantRollRateConfig> params;
  // Time marching: solution frames written over each run besides step 0, >= 1; a handful
  // makes a picture and a loop (a level-1 frame is ≈ 14 MB in single precision). A
  // time-spectral series holds its instances, a rotating frame's one frame.
  int frames = 8;
  // Storage of the frames' arrays (fields, moved coordinates), "single" or "double"; frames
  // are for viewing (checkpoints and the steady start stay double). In canonical() only
  // when not the default, so that the hashes of cases without the key stay as they were.
  FieldPrecision field_precision = FieldPrecision::real_single;
  // Time stepping of the run; unset values fall back to the [solver] table's.
  std::optional<solver::TimeScheme> time_integrator;  // "euler" (the paper's), "ssp_rk2", "ssp_rk3"
  double cfl = 0.0;        // Courant number of Δt, (0, 2]; 0: [solver] cfl
  double time_step = 0.0;  // fixed Δt in D/c∞, > 0; 0: from the CFL number
  // The method of the run (dynstab/implicit/method.hpp): "explicit", "dual_time",
  // "rotating_frame", "time_spectral"; default the fastest validated for the motion
  // (implicit::default_method: time-spectral for harmonic pitch, rotating frame for a roll
  // at α = 0, dual time otherwise).
  implicit::Method method = implicit::Method::dual_time;
  double steps_per_period = 100.0;  // dual time, harmonic pitch, ≥ 8
  double steps_per_degree = 1.0;    // dual time, constant rates, > 0 (case file: 40 for CPRM)
  // dual time: inner iterations may stop below this fraction of the density's rate of change
  // (implicit::DualTimeSettings); in canonical() only when not the default, so that results
  // stored before the criterion (within 1e-5 of it) stay.
  double inner_rate_drop = implicit::DualTimeSettings{}.inner_rate_drop;
  int instances = 5;                // time-spectral, odd, 3..31
  int max_iterations = 1000;        // time-spectral, rotating frame: pseudo-time iterations,
  double residual_drop = 1.0e-2;    // converged when the density residual has dropped by this
  double loads_tolerance = 1.0e-5;  // and the loads are steady to this over 20 iterations
  // explicit, dual time: wall minutes between checkpoints (restart after an interruption;
  // 0: none; the iterative methods take minutes and have none). Not part of canonical():
  // it does not change the results.
  double checkpoint_minutes = 10.0;

  MotionType type() const { return static_cast<MotionType>(params.index()); }
  /// Runs of this motion (one per rate of CPRM / CRRM, one for harmonic pitch).
  std::size_t n_runs() const;
  /// Name of run i: the motion's name, with "_<i+1>" appended when it has several runs.
  std::string run_name(std::size_t run) const;
  /// The motion of run `run` at free-stream Mach `mach` (V = M∞ in units of c∞).
  Motion motion(double mach, std::size_t run = 0) const;
  /// Reads a table with a `type` key; `name` names the run. Errors name file and key.
  static MotionConfig from_section(Section section, std::string name);
  /// Canonical text of every parameter (for stage hashes).
  std::string canonical() const;
};

/// The [motion] table: either one motion (`type` = ...) or named sub-tables
/// [motion.<name>], each with a `type`. A missing table gives no motions.
std::vector<MotionConfig> motions_from_section(Section section);

/// The declarations of the keys of a [motion] table (dynstab/case_schema.hpp).
const KeyTable<MotionConfig>& motion_keys();

}  // namespace dynstab::motion
