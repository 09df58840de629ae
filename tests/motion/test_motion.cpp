// Prescribed motions (paper Eqs. 3.1–3.2, 3.10–3.15): attitude, rates and their conventions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "dynstab/case_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/motion.hpp"

namespace {

using namespace dynstab::motion;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

MotionConfig parse_one(const std::string& toml) {
  auto f = dynstab::CaseFile::parse(toml, "test.toml");
  auto v = motions_from_section(f.section("motion"));
  EXPECT_EQ(v.size(), 1u);
  return v.at(0);
}

Matrix3d ry(double a) {  // active rotation about +y, built by hand
  Matrix3d r;
  r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return r;
}
Matrix3d rx(double a) {
  Matrix3d r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}

// Rᵀ dR/dt by central differences must be the skew matrix of ω_body.
void expect_rate_is_attitude_derivative(const Motion& m, double t) {
  const double h = 1e-5;
  const Attitude a = m.at(t);
  const Matrix3d w = a.R.transpose() * (m.at(t + h).R - m.at(t - h).R) / (2 * h);
  const double scale = 1.0 + a.omega_body.norm();
  EXPECT_LT((w - skew(a.omega_body)).cwiseAbs().maxCoeff(), 1e-8 * scale) << m.name() << " t=" << t;
  // Same through the quaternion: 2 q* ⊗ dq/dt = (0, ω_body).
  const Quaternion qp = m.at(t + h).q, qm = m.at(t - h).q;
  const Quaternion dq{(qp.w - qm.w) / (2 * h), (qp.x - qm.x) / (2 * h), (qp.y - qm.y) / (2 * h),
                      (qp.z - qm.z) / (2 * h)};
  const Quaternion o = a.q.conjugate() * dq;
  EXPECT_NEAR(2 * o.w, 0.0, 1e-8 * scale);
  EXPECT_LT((2 * o.vec() - a.omega_body).norm(), 1e-8 * scale);
}

TEST(HarmonicPitch, AngleOfAttackFollowsEq31InDimensionalForm) {
  const double mach = 1.89, k = 0.1, a0 = 2.0, aa = 1.0;
  const MotionConfig cfg = parse_one(R"(
    [motion]
    type = "harmonic_pitch"
    alpha0_deg = 2.0
    amplitude_deg = 1.0
    reduced_frequency = 0.1
    periods = 3
  )");
  const Motion m = cfg.motion(mach);
  // Eq. 3.1 with dimensional D, p∞, ρ∞, t; the solver's time is t·c∞/D.
  const double d = 0.03, p_inf = 101325.0, rho_inf = 1.225, gamma = 1.4;
  const double c_inf = std::sqrt(gamma * p_inf / rho_inf);
  for (double t_dim : {0.0, 1e-5, 3.7e-4, 1.1e-3}) {
    const double expected = a0 + aa * std::sin(t_dim * 2 * k * mach / d * std::sqrt(gamma * p_inf / rho_inf));
    EXPECT_NEAR(m.at(t_dim * c_inf / d).alpha / deg, expected, 1e-12);
  }
  // Three periods of ω = 2kV/D: T = π D/(k M c∞) (Table 4.7).
  EXPECT_NEAR(m.duration(), 3 * pi / (k * mach), 1e-12);
}

TEST(HarmonicPitch, PitchRateIsReducedFrequencyTimesAmplitudeAtTheMean) {
  const MotionConfig cfg = parse_one("[motion]\ntype = \"harmonic_pitch\"\namplitude_deg = 1.5\nreduced_frequency = 0.05\n");
  const Motion m = cfg.motion(2.49);
  const Attitude a = m.at(0.0);
  // q* = α̇ D/(2V) = αA ω D/(2V) = k αA at α = α0, rising (Eq. 3.3).
  EXPECT_NEAR(a.q_star, 0.05 * 1.5 * deg, 1e-15);
  EXPECT_GT(a.omega_body.y(), 0.0);  // nose-up rate is +ω_y
  EXPECT_NEAR(a.p_star, 0.0, 0.0);
}

TEST(HarmonicPitch, BodyReturnsToItsInitialAttitudeAfterWholePeriods) {
  const MotionConfig cfg = parse_one("[motion]\ntype = \"harmonic_pitch\"\nalpha0_deg = 4\namplitude_deg = 3\nperiods = 2\n");
  const Motion m = cfg.motion(1.89);
  EXPECT_LT((m.at(m.duration()).R - m.initial().R).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((m.at(m.duration() / 2).R - m.initial().R).cwiseAbs().maxCoeff(), 1e-14);  // one period
  EXPECT_GT((m.at(m.duration() / 8).R - m.initial().R).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(Motion, InitialIncidenceGivesTheFreeStreamOfTheConventions) {
  // Free stream V e_x (inertial) seen in the body frame: V(cos α, 0, sin α).
  const MotionConfig cfg = parse_one("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 7\nrate = 0.01\n");
  const Attitude a = cfg.motion(1.5).initial();
  const Vector3d wind = a.R.transpose() * Vector3d::UnitX();
  EXPECT_LT((wind - Vector3d(std::cos(7 * deg), 0, std::sin(7 * deg))).norm(), 1e-15);
  // and the nose (−x from the CG) points up.
  EXPECT_GT((a.R * Vector3d(-1, 0, 0)).z(), 0.0);
}

TEST(Motion, AttitudeIsIncidenceAfterRollInThatOrder) {
  // R = R_y(α) · R_x(−φ): roll about the body axis first, then the incidence.
  const Quaternion q = attitude_quaternion(0.3, 0.8);
  EXPECT_LT((q.rotation_matrix() - ry(0.3) * rx(-0.8)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT((q.rotation_matrix() - rx(-0.8) * ry(0.3)).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(Motion, AngularVelocityIsTheDerivativeOfTheAttitude) {
  const std::vector<std::string> cases = {
      "[motion]\ntype = \"harmonic_pitch\"\nalpha0_deg = 5\namplitude_deg = 10\nreduced_frequency = 0.2\n",
      "[motion]\ntype = \"harmonic_pitch\"\nalpha0_deg = -3\namplitude_deg = 20\nreduced_frequency = 0.3\nroll_rate = 0.05\nphi_deg = 30\n",
      "[motion]\ntype = \"constant_pitch_rate\"\nalpha_start_deg = -4\nalpha_end_deg = 0\nrate = [0.01, 0.02]\nphi_deg = 45\n",
      "[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 10\nrate = -0.02\nroll_angle_deg = 90\n",
  };
  for (const auto& text : cases) {
    const MotionConfig cfg = parse_one(text);
    for (std::size_t run = 0; run < cfg.n_runs(); ++run) {
      const Motion m = cfg.motion(1.89, run);
      for (double f : {0.05, 0.3, 0.77}) expect_rate_is_attitude_derivative(m, f * m.duration());
    }
  }
}

TEST(ConstantPitchRate, ReachesAlphaEndAtDeltaAlphaOverQ) {
  const MotionConfig cfg = parse_one(R"(
    [motion]
    type = "constant_pitch_rate"
    alpha_start_deg = 2
    alpha_end_deg = 0
    rate = [-0.002, -0.003]
  )");
  ASSERT_EQ(cfg.n_runs(), 2u);
  const double mach = 1.89;
  for (std::size_t run = 0; run < 2; ++run) {
    const double q_star = run == 0 ? -0.002 : -0.003;
    const Motion m = cfg.motion(mach, run);
    // Table 4.7: Δt = Δα D / (2 M q* c∞).
    const double expected_t = (-2 * deg) / (2 * mach * q_star);
    EXPECT_NEAR(m.duration(), expected_t, 1e-12 * expected_t);
    EXPECT_NEAR(m.at(m.duration()).alpha, 0.0, 1e-15);
    EXPECT_NEAR(m.at(0.0).alpha, 2 * deg, 1e-15);
    const Attitude mid = m.at(0.4 * m.duration());
    EXPECT_NEAR(mid.q_star, q_star, 1e-15);
    EXPECT_NEAR(mid.p_star, 0.0, 0.0);
  }
  EXPECT_EQ(cfg.run_name(0), "constant_pitch_rate_1");
  EXPECT_EQ(cfg.run_name(1), "constant_pitch_rate_2");
}

TEST(ConstantRollRate, RollAngleIsRateTimesTimeRightHandedAboutTheForwardAxis) {
  const MotionConfig cfg = parse_one("[motion]\ntype = \"constant_roll_rate\"\nrate = 0.01\nroll_angle_deg = 45\n");
  const double mach = 1.89;
  const Motion m = cfg.motion(mach);
  const double p = 2 * 0.01 * mach;  // p* = pD/(2V)
  EXPECT_NEAR(m.duration(), 45 * deg / p, 1e-12);
  for (double t : {0.0, 1.0, 7.3, m.duration()}) {
    const Attitude a = m.at(t);
    EXPECT_NEAR(a.phi, p * t, 1e-14);
    EXPECT_NEAR(a.p_star, 0.01, 1e-16);
    EXPECT_NEAR(a.omega_body.x(), -p, 1e-16);  // p = −ω_x
  }
  // Right-handed about −x turns the top fin (+z) towards starboard (+y).
  const Vector3d top = m.at(1.0).R * Vector3d::UnitZ();
  EXPECT_GT(top.y(), 0.0);
  EXPECT_NEAR(std::atan2(top.y(), top.z()), p * 1.0, 1e-14);
}

TEST(ConstantRollRate, RollingAtIncidenceKeepsTheBodyAxisFixedAndTurnsTheWindInTheBodyFrame) {
  const MotionConfig cfg = parse_one("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 10\nrate = 0.02\nroll_angle_deg = 360\n");
  const Motion m = cfg.motion(2.0);
  const Vector3d axis0 = m.initial().R * Vector3d::UnitX();
  for (double f : {0.1, 0.4, 0.9}) {
    const Attitude a = m.at(f * m.duration());
    EXPECT_LT((a.R * Vector3d::UnitX() - axis0).norm(), 1e-15);
    // Wind in body axes: (cos α, −sin α sin φ, sin α cos φ), total incidence α.
    const Vector3d wind = a.R.transpose() * Vector3d::UnitX();
    const double al = 10 * deg;
    EXPECT_LT((wind - Vector3d(std::cos(al), -std::sin(al) * std::sin(a.phi), std::sin(al) * std::cos(a.phi))).norm(), 1e-15);
    EXPECT_NEAR(a.q_star, 0.0, 0.0);
  }
}

TEST(MotionConfig, NamedTablesGiveSeveralMotions) {
  auto f = dynstab::CaseFile::parse(R"(
    [motion.pitch]
    type = "harmonic_pitch"
    frames = 10
    [motion.roll]
    type = "constant_roll_rate"
    rate = 0.01
    method = "explicit"
    [motion.roll.explicit]
    time_integrator = "euler"
    time_step = 0.002
  )", "test.toml");
  const auto v = motions_from_section(f.section("motion"));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "pitch");
  EXPECT_EQ(v[0].type(), MotionType::harmonic_pitch);
  EXPECT_EQ(v[0].frames, 10);
  EXPECT_FALSE(v[0].time_integrator.has_value());  // falls back to [solver]
  EXPECT_EQ(v[1].time_integrator, dynstab::solver::TimeScheme::euler);
  EXPECT_EQ(v[1].time_step, 0.002);
  EXPECT_EQ(v[1].name, "roll");
  EXPECT_EQ(v[1].n_runs(), 1u);
  EXPECT_EQ(v[1].run_name(0), "roll");
  EXPECT_NE(v[0].canonical(), v[1].canonical());
}

TEST(MotionConfig, BadInputIsAnErrorNamingTheKey) {
  auto err = [](const std::string& toml) -> std::string {
    try {
      auto f = dynstab::CaseFile::parse(toml, "bad.toml");
      motions_from_section(f.section("motion"));
    } catch (const dynstab::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\nperiod = 3\n").find("motion.period"), std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"wobble\"\n").find("motion.type"), std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\nreduced_frequency = 0\n").find("reduced_frequency"), std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"constant_pitch_rate\"\nalpha_start_deg = -4\nalpha_end_deg = 0\nrate = [0.01, -0.01]\n").find("motion.rate"), std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"constant_roll_rate\"\nrate = 0\n").find("motion.rate"), std::string::npos);
  EXPECT_NE(err("[motion.a]\nalpha0_deg = 1\n").find("motion.a.type"), std::string::npos);
  EXPECT_NE(err("[motion]\nalpha0_deg = 1\n").find("motion.alpha0_deg"), std::string::npos);
  const std::string integrator =
      err("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"explicit\"\n[motion.explicit]\ntime_integrator = \"rk4\"\n");
  EXPECT_NE(integrator.find("ssp_rk3"), std::string::npos) << integrator;
  EXPECT_NE(integrator.find("motion.explicit.time_integrator"), std::string::npos) << integrator;
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"explicit\"\n[motion.explicit]\ncfl = 3\n")
                .find("motion.explicit.cfl"),
            std::string::npos);
}

// Frames are for viewing: a handful by default, in single precision unless the case asks
// for double. A case that does not set field_precision keeps the canonical text (the task
// hash) it had before the key existed: the texts below were printed by that version.
TEST(MotionConfig, FieldPrecisionIsSingleByDefaultAndOnlyAnotherValueChangesTheHash) {
  const MotionConfig d = parse_one("[motion]\ntype = \"harmonic_pitch\"\n");
  EXPECT_EQ(d.frames, 8);
  EXPECT_EQ(d.field_precision, FieldPrecision::real_single);
  const std::string before_pitch =
      "name=harmonic_pitch;type=harmonic_pitch;frames=24;time_integrator=solver;cfl=0;time_step=0;"
      "method=time_spectral;instances=5;max_iterations=1000;residual_drop=0.01;loads_tolerance=1.0000000000000001e-05;"
      "alpha0_deg=0;amplitude_deg=1;reduced_frequency=0.10000000000000001;periods=3;phi_deg=0;roll_rate=0";
  const std::string before_roll =
      "name=constant_roll_rate;type=constant_roll_rate;frames=24;time_integrator=solver;cfl=0;time_step=0;"
      "method=rotating_frame;max_iterations=1000;residual_drop=0.01;loads_tolerance=1.0000000000000001e-05;"
      "alpha_deg=0;roll_angle_deg=30;phi_start_deg=0;rate=0.02,";
  EXPECT_EQ(parse_one("[motion]\ntype = \"harmonic_pitch\"\nframes = 24\n").canonical(), before_pitch);
  EXPECT_EQ(parse_one("[motion]\ntype = \"harmonic_pitch\"\nframes = 24\nfield_precision = \"single\"\n").canonical(),
            before_pitch);
  EXPECT_EQ(parse_one("[motion]\ntype = \"constant_roll_rate\"\nrate = 0.02\nframes = 24\n").canonical(), before_roll);
  const MotionConfig dbl =
      parse_one("[motion]\ntype = \"harmonic_pitch\"\nframes = 24\nfield_precision = \"double\"\n");
  EXPECT_EQ(dbl.field_precision, FieldPrecision::real_double);
  EXPECT_NE(dbl.canonical(), before_pitch);
  EXPECT_NE(dbl.canonical().find(";field_precision=double"), std::string::npos) << dbl.canonical();
  try {
    parse_one("[motion]\ntype = \"harmonic_pitch\"\nfield_precision = \"half\"\n");
    ADD_FAILURE() << "field_precision = \"half\" accepted";
  } catch (const dynstab::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("motion.field_precision"), std::string::npos) << what;
    EXPECT_NE(what.find("\"single\", \"double\""), std::string::npos) << what;
  }
}

// the method per motion by name; the default is the fastest validated one.
TEST(MotionConfig, MethodIsChosenByNameWithTheFastestValidatedAsDefault) {
  using dynstab::implicit::Method;
  auto one = [](const std::string& toml) {
    auto f = dynstab::CaseFile::parse(toml, "m.toml");
    return motions_from_section(f.section("motion")).front();
  };
  auto err = [&](const std::string& toml) -> std::string {
    try {
      one(toml);
    } catch (const dynstab::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(one("[motion]\ntype = \"harmonic_pitch\"\n").method, Method::time_spectral);
  EXPECT_EQ(one("[motion]\ntype = \"harmonic_pitch\"\nroll_rate = 0.01\n").method, Method::dual_time);
  EXPECT_EQ(one("[motion]\ntype = \"constant_pitch_rate\"\n").method, Method::dual_time);
  EXPECT_EQ(one("[motion]\ntype = \"constant_pitch_rate\"\n").steps_per_degree, 40.0);  // resolves the start
  EXPECT_EQ(one("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 4\n").steps_per_degree, 1.0);
  EXPECT_EQ(one("[motion]\ntype = \"constant_roll_rate\"\n").method, Method::rotating_frame);
  EXPECT_EQ(one("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 4\n").method, Method::dual_time);
  const auto dual =
      one("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"dual_time\"\n[motion.dual_time]\nsteps_per_period = 40\n");
  EXPECT_EQ(dual.method, Method::dual_time);
  EXPECT_EQ(dual.steps_per_period, 40.0);
  const auto ts = one("[motion]\ntype = \"harmonic_pitch\"\n[motion.time_spectral]\ninstances = 7\nmax_iterations = 50\n");
  EXPECT_EQ(ts.instances, 7);
  EXPECT_EQ(ts.max_iterations, 50);
  EXPECT_EQ(ts.residual_drop, 1e-2);
  EXPECT_EQ(one("[motion]\ntype = \"constant_roll_rate\"\n[motion.rotating_frame]\nload_tolerance = 1e-6\n").loads_tolerance,
            1e-6);
  EXPECT_NE(err("[motion]\ntype = \"constant_roll_rate\"\n[motion.rotating_frame]\nresidual_drop = 1\n")
                .find("motion.rotating_frame.residual_drop"),
            std::string::npos);
  EXPECT_NE(ts.canonical(), one("[motion]\ntype = \"harmonic_pitch\"\n").canonical());
  EXPECT_EQ(one("[motion]\ntype = \"constant_roll_rate\"\nmethod = \"explicit\"\n[motion.explicit]\ncfl = 0.5\n").cfl, 0.5);
  // Errors name the key and say why.
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"implicit\"\n").find("motion.method"), std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"constant_roll_rate\"\nalpha_deg = 4\nmethod = \"rotating_frame\"\n")
                .find("alpha_deg = 0"),
            std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"constant_pitch_rate\"\nmethod = \"time_spectral\"\n").find("motion.method"),
            std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\nroll_rate = 0.01\nmethod = \"time_spectral\"\n").find("roll_rate = 0"),
            std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\n[motion.time_spectral]\ninstances = 4\n")
                .find("motion.time_spectral.instances"),
            std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"harmonic_pitch\"\n[motion.explicit]\ncfl = 0.5\n").find("motion.explicit.cfl"),
            std::string::npos);
  EXPECT_NE(err("[motion]\ntype = \"constant_pitch_rate\"\n[motion.dual_time]\nsteps_per_period = 50\n")
                .find("motion.dual_time.steps_per_period"),
            std::string::npos);  // per degree for constant rates
}

// The keys of the earlier layout (one flat motion table): refused, naming where each key
// is now.
TEST(MotionConfig, RefusesOldKeyNamesNamingTheirNewPlace) {
  auto err = [](const std::string& toml) -> std::string {
    try {
      motions_from_section(dynstab::CaseFile::parse(toml, "old.toml").section("motion"));
    } catch (const dynstab::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string loads = err("[motion]\ntype = \"constant_roll_rate\"\nloads_tolerance = 1e-6\n");
  EXPECT_NE(loads.find("motion.loads_tolerance"), std::string::npos) << loads;
  EXPECT_NE(loads.find("load_tolerance"), std::string::npos) << loads;
  EXPECT_NE(loads.find("[motion.rotating_frame] load_tolerance"), std::string::npos) << loads;
  const std::string instances = err("[motion.pitch]\ntype = \"harmonic_pitch\"\ninstances = 5\n");
  EXPECT_NE(instances.find("motion.pitch.instances"), std::string::npos) << instances;
  EXPECT_NE(instances.find("[motion.pitch.time_spectral] instances"), std::string::npos) << instances;
  const std::string cfl = err("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"explicit\"\ncfl = 0.5\n");
  EXPECT_NE(cfl.find("[motion.explicit] cfl"), std::string::npos) << cfl;
  const std::string steps =
      err("[motion]\ntype = \"constant_pitch_rate\"\nmethod = \"dual_time\"\nsteps_per_degree = 40\n");
  EXPECT_NE(steps.find("[motion.dual_time] steps_per_degree"), std::string::npos) << steps;
}

// A key in the table of a method that does not run is an error naming the method it needs.
TEST(MotionConfig, AKeyOfAnotherMethodsTableIsRefused) {
  auto err = [](const std::string& toml) -> std::string {
    try {
      motions_from_section(dynstab::CaseFile::parse(toml, "m.toml").section("motion"));
    } catch (const dynstab::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string ts =
      err("[motion]\ntype = \"harmonic_pitch\"\nmethod = \"dual_time\"\n[motion.time_spectral]\ninstances = 5\n");
  EXPECT_NE(ts.find("motion.time_spectral.instances"), std::string::npos) << ts;
  EXPECT_NE(ts.find("method = \"time_spectral\""), std::string::npos) << ts;
  const std::string rf = err("[motion.roll]\ntype = \"constant_roll_rate\"\nmethod = \"dual_time\"\n"
                             "[motion.roll.rotating_frame]\nmax_iterations = 50\n");
  EXPECT_NE(rf.find("motion.roll.rotating_frame.max_iterations"), std::string::npos) << rf;
  EXPECT_NE(rf.find("method = \"rotating_frame\""), std::string::npos) << rf;
  const std::string ex = err("[motion]\ntype = \"constant_pitch_rate\"\n[motion.explicit]\ntime_step = 0.01\n");
  EXPECT_NE(ex.find("motion.explicit.time_step"), std::string::npos) << ex;
  EXPECT_NE(ex.find("method = \"explicit\""), std::string::npos) << ex;
}

}  // namespace
