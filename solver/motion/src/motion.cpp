// Prescribed motions: attitude R(t) = R_y(α)·R_x(−φ), body rates and the [motion] table
// (paper Eqs. 3.1–3.2, 3.10–3.15; conventions in dynstab/motion.hpp, α(t), φ(t) and the
// rates in dynstab/kinematics.hpp).
#include "dynstab/motion.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dynstab/errors.hpp"

namespace dynstab::motion {

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

Quaternion rotation_x(double angle) { return Quaternion::from_axis_angle(Eigen::Vector3d::UnitX(), angle); }
Quaternion rotation_y(double angle) { return Quaternion::from_axis_angle(Eigen::Vector3d::UnitY(), angle); }

Quaternion attitude_quaternion(double alpha, double phi) {
  return rotation_y(alpha) * rotation_x(-phi);
}

Motion::Motion(std::string name, AngleSchedule pitch, AngleSchedule roll, double speed, double duration)
    : Motion(std::move(name), kinematics::PrescribedMotion{pitch, roll, speed, duration}) {}

Motion::Motion(std::string name, const kinematics::PrescribedMotion& motion)
    : name_(std::move(name)), prescribed_(motion) {
  if (!(speed() > 0.0)) throw InputError("motion " + name_ + ": free-stream speed must be > 0");
  if (!(duration() > 0.0) || !std::isfinite(duration()))
    throw InputError("motion " + name_ + ": duration must be finite and > 0");
}

Attitude Motion::at(double t) const {
  const kinematics::MotionState s = prescribed_.at(t);
  Attitude a;
  a.t = t;
  a.alpha = s.alpha;
  a.phi = s.phi;
  a.q = attitude_quaternion(a.alpha, a.phi);
  a.R = a.q.rotation_matrix();
  // ω_body = α̇ R_x(φ) e_y − φ̇ e_x = (−p, q, −r) (header comment).
  a.omega_body = Eigen::Vector3d(-s.rates.p, s.rates.q, -s.rates.r);
  a.p_star = s.reduced.p_star;
  a.q_star = s.reduced.q_star;
  a.r_star = s.reduced.r_star;
  return a;
}

// ---- configuration ------------------------------------------------------------------

std::size_t MotionConfig::n_runs() const {
  if (auto* c = std::get_if<ConstantPitchRateConfig>(&params)) return c->rates.size();
  if (auto* c = std::get_if<ConstantRollRateConfig>(&params)) return c->rates.size();
  return 1;
}

std::string MotionConfig::run_name(std::size_t run) const {
  return n_runs() == 1 ? name : name + "_" + std::to_string(run + 1);
}

Motion MotionConfig::motion(double mach, std::size_t run) const {
  if (!(mach > 0.0)) throw InputError("motion " + name + ": Mach number must be > 0");
  if (run >= n_runs())
    throw InputError("motion " + name + ": run " + std::to_string(run) + " of " + std::to_string(n_runs()));
  const double speed = kinematics::speed_of_mach(mach);
  const std::string label = run_name(run);
  if (auto* h = std::get_if<HarmonicPitchConfig>(&params))
    return Motion(label, kinematics::harmonic_pitch(h->alpha0_deg * deg, h->amplitude_deg * deg, h->reduced_frequency,
                                                    h->periods, speed, h->phi_deg * deg, h->roll_rate));
  if (auto* c = std::get_if<ConstantPitchRateConfig>(&params))
    return Motion(label, kinematics::constant_pitch_rate(c->alpha_start_deg * deg,
                                                         (c->alpha_end_deg - c->alpha_start_deg) * deg, c->rates[run],
                                                         speed, c->phi_deg * deg));
  const auto& r = std::get<ConstantRollRateConfig>(params);
  return Motion(label, kinematics::constant_roll_rate(r.alpha_deg * deg, r.phi_start_deg * deg, r.roll_angle_deg * deg,
                                                      r.rates[run], speed));
}

namespace {

// Ranges of the motion keys. The rates are non-dimensional, x* = xD/(2V). Valid: what
// still is the prescribed motion of a projectile; recommended: where the derivative the
// motion measures is linear in its rate (paper Chapter 3 and §4.1).
const Bounds angle = Bounds::closed(-90.0, 90.0);
const Bounds roll_attitude = Bounds::closed(-360.0, 360.0);
// An inviscid solution has no leeward separation: beyond ~30° the body vortices, which
// the Euler equations miss, carry much of the normal force.
const Recommended attached = Recommended::magnitude_at_most(
    30.0, "the leeward flow separates into body vortices an inviscid solution does not capture");
// |p*| and |q*| >= 1e-5: a derivative is a load change divided by the rate, and below it
// the change (Clp·p* ≈ 2e-4, Cmq·q* ≈ 4e-3) sinks towards the solver's convergence level.
// |p*|, |q*| <= 1: at 1 the body turns a radian while the flow travels half a diameter;
// faster is a tumble, not the small motion a derivative describes.
const Bounds roll_rate_range = Bounds::magnitude_in(1e-5, 1.0);
// The tips of 1 D fins (1.5 D out) move at 3 p* V: at p* = 0.05 a helix of 8.5°, where
// the fin sections stop being linear in their incidence (the paper's Table 4.6 stays at
// 0.001–0.02).
const Recommended linear_roll = Recommended::magnitude_at_most(0.05, "the roll damping is no longer linear in p*");
// A pitch rate q* gives the fins, 4.5 D behind the CG, an induced incidence of 2 q*·4.5:
// 10° at q* = 0.02 (the largest of the paper's Table 4.5).
const Bounds pitch_rate_range = Bounds::magnitude_in(1e-5, 1.0);
const Recommended linear_pitch = Recommended::magnitude_at_most(
    0.02, "the fins' induced incidence (2 q* x 4.5 D = 10 deg at 0.02) leaves the linear range of Cmq");

}  // namespace

MotionConfig MotionConfig::from_section(Section s, std::string name) {
  MotionConfig m;
  m.name = std::move(name);
  if (!s.has("type"))
    s.fail("type", "one of \"harmonic_pitch\", \"constant_pitch_rate\", \"constant_roll_rate\" (this key is required)");
  const MotionType type = s.choice("type", MotionType::harmonic_pitch,
                                   {{"harmonic_pitch", MotionType::harmonic_pitch},
                                    {"constant_pitch_rate", MotionType::constant_pitch_rate},
                                    {"constant_roll_rate", MotionType::constant_roll_rate}});
  switch (type) {
    case MotionType::harmonic_pitch: {
      HarmonicPitchConfig h;
      h.alpha0_deg = s.number("alpha0_deg", h.alpha0_deg, angle, attached);
      // αA >= 0.001°: below, the load oscillation (Cmα·αA ≈ 5e-4) is at the solver's
      // convergence level. The pitch damping is linear to a few degrees (Table 4.4 spans
      // 0.2–3°, insensitive); at 45° the body sweeps through stall.
      h.amplitude_deg = s.number("amplitude_deg", h.amplitude_deg, Bounds::closed(1e-3, 45.0),
                                 Recommended::at_most(5.0, "Cmq + Cmalpha-dot is no longer linear in the amplitude "
                                                           "(Table 4.4 keeps to 0.2-3 deg)"));
      // k = ωD/(2V) in [1e-5, 2]: a period lasts πD/k of flow travel, 1.6 D at k = 2, a
      // sixth of the body; the derivative of a quasi-steady response needs k well under 1
      // (Table 4.3: insensitive over 0.005–0.2). At small k the damping is a small part of
      // the response, k (Cmq + Cmα̇)/Cmα ≈ 13 k on the Basic Finner.
      h.reduced_frequency =
          s.number("reduced_frequency", h.reduced_frequency, Bounds::closed(1e-5, 2.0),
                   Recommended::within(1e-3, 0.2,
                                       "the damping is about 1 % of the response at k = 0.001 and a time-marched "
                                       "period lasts about 10^6 steps on level 1",
                                       "the response is no longer quasi-steady: the derivative depends on k (Table "
                                       "4.3 keeps to 0.001-0.2)"));
      // Periods: a test of the machinery may run a fraction of one; 100 are 30 times the
      // paper's 3 (recommended below, for the time-marching methods).
      h.periods = s.number("periods", h.periods, Bounds::closed(0.01, 100.0));
      h.phi_deg = s.number("phi_deg", h.phi_deg, roll_attitude);
      h.roll_rate = s.number("roll_rate", h.roll_rate, Bounds::closed(-1.0, 1.0));
      if (h.roll_rate != 0.0 && !roll_rate_range.contains(h.roll_rate))
        s.fail("roll_rate", "0 (no roll) or " + roll_rate_range.describe());
      s.warn_outside("roll_rate", h.roll_rate, linear_roll);
      if (std::abs(h.alpha0_deg) + h.amplitude_deg > 90.0)
        s.fail("amplitude_deg", "|alpha0_deg| + amplitude_deg <= 90");
      m.params = h;
      break;
    }
    case MotionType::constant_pitch_rate: {
      ConstantPitchRateConfig c;
      c.alpha_start_deg = s.number("alpha_start_deg", c.alpha_start_deg, angle, attached);
      c.alpha_end_deg = s.number("alpha_end_deg", c.alpha_end_deg, angle, attached);
      c.rates = s.numbers("rate", c.rates, pitch_rate_range, linear_pitch);
      c.phi_deg = s.number("phi_deg", c.phi_deg, roll_attitude);
      const double delta = c.alpha_end_deg - c.alpha_start_deg;
      // A travel under 0.01° lasts a few tens of steps of the start-up transient: nothing
      // to read.
      if (!(std::abs(delta) >= 0.01)) s.fail("alpha_end_deg", "a value at least 0.01 deg from alpha_start_deg");
      for (double q : c.rates)
        if (!(q * delta > 0.0))
          s.fail("rate", std::string("rates q* of the sign of alpha_end_deg - alpha_start_deg (") +
                             (delta > 0 ? "> 0" : "< 0") + ")");
      m.params = c;
      break;
    }
    case MotionType::constant_roll_rate: {
      ConstantRollRateConfig r;
      r.alpha_deg = s.number("alpha_deg", r.alpha_deg, angle, attached);
      // Up to 10 revolutions (recommended below, for the time-marching methods).
      r.roll_angle_deg = s.number("roll_angle_deg", r.roll_angle_deg, Bounds::closed(0.1, 3600.0));
      r.phi_start_deg = s.number("phi_start_deg", r.phi_start_deg, roll_attitude);
      r.rates = s.numbers("rate", r.rates, roll_rate_range, linear_roll);
      m.params = r;
      break;
    }
  }
  // A level-1 frame is ≈ 14 MB in single precision: 10 000 frames are 140 GB.
  m.frames = static_cast<int>(s.integer("frames", m.frames, Bounds::closed(1, 10000),
                                        Recommended::at_most(200, "each level-1 frame is about 14 MB")));
  m.field_precision = s.choice("field_precision", m.field_precision,
                               {{"single", FieldPrecision::real_single}, {"double", FieldPrecision::real_double}});
  if (s.has("time_integrator"))
    m.time_integrator = s.choice("time_integrator", solver::TimeScheme::euler,
                                 {{"euler", solver::TimeScheme::euler},
                                  {"ssp_rk2", solver::TimeScheme::ssp_rk2},
                                  {"ssp_rk3", solver::TimeScheme::ssp_rk3}});
  // As [solver] cfl. A fixed Δt of 1e-6 D/c∞ is 1000 times under the level-3 CFL step,
  // one of 1 D/c∞ above that of any cell near the body (<= 0.35 D).
  m.cfl = s.number("cfl", 0.0, Bounds::closed(0.01, 2.0),
                   Recommended::at_most(1.0, "the explicit schemes are unstable above a Courant number of about 1"));
  m.time_step = s.number("time_step", 0.0, Bounds::closed(1e-6, 1.0));

  // Method: by name, default the fastest validated for the motion.
  double alpha_start = 0.0;
  bool periodic = true;
  if (auto* h = std::get_if<HarmonicPitchConfig>(&m.params)) {
    alpha_start = h->alpha0_deg * deg;
    periodic = h->roll_rate == 0.0;
  } else if (auto* c = std::get_if<ConstantPitchRateConfig>(&m.params)) {
    alpha_start = c->alpha_start_deg * deg;
  } else {
    alpha_start = std::get<ConstantRollRateConfig>(m.params).alpha_deg * deg;
  }
  const MotionType kind = type;
  implicit::Method fallback = implicit::default_method(kind, alpha_start);
  if (fallback == implicit::Method::time_spectral && !periodic) fallback = implicit::Method::dual_time;
  m.method = s.choice("method", fallback,
                      {{"explicit", implicit::Method::explicit_time},
                       {"dual_time", implicit::Method::dual_time},
                       {"rotating_frame", implicit::Method::rotating_frame},
                       {"time_spectral", implicit::Method::time_spectral}});
  if (!implicit::method_applies(m.method, kind, alpha_start) || (m.method == implicit::Method::time_spectral && !periodic))
    s.fail("method", m.method == implicit::Method::rotating_frame
                         ? "\"explicit\" or \"dual_time\" (\"rotating_frame\" needs a constant_roll_rate at alpha_deg = 0)"
                         : "\"explicit\" or \"dual_time\" (\"time_spectral\" needs a harmonic_pitch with roll_rate = 0)");
  const bool explicit_run = m.method == implicit::Method::explicit_time;
  if (explicit_run || m.method == implicit::Method::dual_time) {
    // A harmonic fit drops [derive] skip_periods (1) start-up periods and needs a whole
    // one after them.
    if (auto* h = std::get_if<HarmonicPitchConfig>(&m.params); h && s.has("periods"))
      s.warn_outside("periods", h->periods,
                     Recommended::at_least(2.0, "after the start-up period ([derive] skip_periods = 1) less than "
                                                "one period is left to fit"));
    // The first degrees of a roll are the start-up transient ([derive] roll_skip_deg = 10
    // drops them); the fin passages repeat every 360°/n, so beyond two revolutions a run
    // only gets longer.
    if (auto* r = std::get_if<ConstantRollRateConfig>(&m.params); r && s.has("roll_angle_deg"))
      s.warn_outside("roll_angle_deg", r->roll_angle_deg,
                     Recommended::within(10.0, 720.0,
                                         "the run ends inside the start-up transient ([derive] roll_skip_deg = 10)",
                                         "the loads repeat every revolution: more only take longer"));
  }
  for (const char* key : {"time_integrator", "cfl", "time_step"})
    if (!explicit_run && s.has(key))
      s.fail(key, std::string("no ") + key + " with method \"" + std::string(implicit::method_name(m.method)) +
                      "\" (it sets the explicit run's time step)");
  if (m.method == implicit::Method::dual_time) {
    if (type == MotionType::harmonic_pitch)
      m.steps_per_period = s.number("steps_per_period", m.steps_per_period, Bounds::closed(8.0, 1.0e6));
    else
      // CPRM reads Cm at the end of a run of a few flow-through times that starts
      // impulsively, so the transient must be resolved in time: on level 0 (M 1.89,
      // q* = −0.002/−0.003, 2° → 0°) 2, 10, 40 steps per degree give Cmq + Cmα̇ −0.9 %,
      // +0.6 %, −0.03 % from the explicit run (docs/performance.md). A steady roll needs few.
      m.steps_per_degree = s.number("steps_per_degree", type == MotionType::constant_pitch_rate ? 40.0 : 1.0,
                                    Bounds::closed(0.01, 1.0e4));
    if (type == MotionType::constant_pitch_rate && s.has("steps_per_degree"))
      s.warn_outside("steps_per_degree", m.steps_per_degree,
                     Recommended::at_least(10.0, "the start-up transient is not resolved (2 and 10 steps per degree "
                                                 "miss the explicit Cmq + Cmalpha-dot by 0.9 and 0.6 %)"));
  }
  // Read for every method (one case file, several methods); only time marching uses it.
  m.checkpoint_minutes = s.number("checkpoint_minutes", m.checkpoint_minutes, Bounds::closed(0.0, 1.0e6));
  if (m.method == implicit::Method::time_spectral) {
    m.instances = static_cast<int>(s.integer("instances", m.instances, Bounds::closed(3, 31)));
    if (m.instances % 2 == 0) s.fail("instances", "an odd number of time instances (3, 5, 7, ...)");
  }
  if (m.method == implicit::Method::time_spectral || m.method == implicit::Method::rotating_frame) {
    m.max_iterations = static_cast<int>(s.integer("max_iterations", m.max_iterations, Bounds::closed(1, 1000000)));
    const std::string never = "below double-precision round-off the criterion is never met and the run goes to "
                              "max_iterations";
    m.residual_drop = s.number("residual_drop", m.residual_drop, Bounds::open(0.0, 1.0),
                               Recommended::at_least(1e-12, never));
    // A change of 1 in a coefficient is the size of the coefficients themselves.
    m.loads_tolerance = s.number("loads_tolerance", m.loads_tolerance, Bounds::left_open(0.0, 1.0),
                                 Recommended::within(1e-12, 1e-2, never,
                                                     "loads that move by this much over 20 iterations are not "
                                                     "converged"));
  }
  s.finish();
  return m;
}

std::string MotionConfig::canonical() const {
  std::ostringstream os;
  os.precision(17);
  os << "name=" << name << ";type=" << motion_type_name(type()) << ";frames=" << frames
     << ";time_integrator=" << (time_integrator ? solver::time_scheme_name(*time_integrator) : "solver")
     << ";cfl=" << cfl << ";time_step=" << time_step << ";method=" << implicit::method_name(method);
  if (method == implicit::Method::dual_time)
    os << ";steps_per_period=" << steps_per_period << ";steps_per_degree=" << steps_per_degree;
  if (method == implicit::Method::time_spectral) os << ";instances=" << instances;
  if (field_precision != MotionConfig{}.field_precision)
    os << ";field_precision=" << (field_precision == FieldPrecision::real_single ? "single" : "double");
  if (method == implicit::Method::time_spectral || method == implicit::Method::rotating_frame)
    os << ";max_iterations=" << max_iterations << ";residual_drop=" << residual_drop
       << ";loads_tolerance=" << loads_tolerance;
  if (auto* h = std::get_if<HarmonicPitchConfig>(&params))
    os << ";alpha0_deg=" << h->alpha0_deg << ";amplitude_deg=" << h->amplitude_deg
       << ";reduced_frequency=" << h->reduced_frequency << ";periods=" << h->periods
       << ";phi_deg=" << h->phi_deg << ";roll_rate=" << h->roll_rate;
  if (auto* c = std::get_if<ConstantPitchRateConfig>(&params)) {
    os << ";alpha_start_deg=" << c->alpha_start_deg << ";alpha_end_deg=" << c->alpha_end_deg
       << ";phi_deg=" << c->phi_deg << ";rate=";
    for (double q : c->rates) os << q << ",";
  }
  if (auto* r = std::get_if<ConstantRollRateConfig>(&params)) {
    os << ";alpha_deg=" << r->alpha_deg << ";roll_angle_deg=" << r->roll_angle_deg
       << ";phi_start_deg=" << r->phi_start_deg << ";rate=";
    for (double p : r->rates) os << p << ",";
  }
  return os.str();
}

std::vector<MotionConfig> motions_from_section(Section s) {
  std::vector<MotionConfig> out;
  if (!s.present()) return out;
  if (s.has("type")) {
    // Single motion: [motion] type = "...". Named after its type.
    Section copy = s;
    const std::string type = copy.string("type");
    out.push_back(MotionConfig::from_section(s, type));
    return out;
  }
  // A motion's name is part of its folder's, motion_<name>_<run>/, and of the label of
  // its tasks: short enough for any file system (255 bytes a name).
  constexpr std::size_t max_motion_name = 64;
  std::vector<std::string> folded;  // names ignoring case: one folder on a case-insensitive file system
  for (const std::string& key : s.keys()) {
    std::string lower = key;
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (std::find(folded.begin(), folded.end(), lower) != folded.end())
      s.fail(key, "a motion name that differs from the others in more than case (their output folders would be "
                  "one on a case-insensitive file system)");
    folded.push_back(lower);
    bool ok = !key.empty() && key.size() <= max_motion_name;
    for (char ch : key)
      ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-');
    if (!ok)
      s.fail(key, "a motion name of letters, digits, '_' or '-', at most " + std::to_string(max_motion_name) +
                      " characters (it names an output folder)");
    out.push_back(MotionConfig::from_section(s.sub(key), key));
  }
  if (out.empty()) s.fail("type", "a motion type, or named [motion.<name>] tables");
  s.finish();
  return out;
}

}  // namespace dynstab::motion
