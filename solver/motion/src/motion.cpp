// Prescribed motions: attitude R(t) = R_y(α)·R_x(−φ), body rates and the [motion] table
// (paper Eqs. 3.1–3.2, 3.10–3.15; conventions in dynstab/motion.hpp, α(t), φ(t) and the
// rates in dynstab/kinematics.hpp).
#include "dynstab/motion.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "dynstab/errors.hpp"
#include "dynstab/solver/config.hpp"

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

using K = Key<MotionConfig>;
using Method = implicit::Method;

template <class P>
bool is(const MotionConfig& m) {
  return std::holds_alternative<P>(m.params);
}

// A field of the motion type P. Read and hashed only for a motion of that type; its
// documented default is P's.
template <class P, class T>
K param(std::string name, T P::*member, const std::string& type_name) {
  auto ref = [member](MotionConfig& m) -> T& {
    static P shown;  // the documented default, for a motion of another type
    if (P* p = std::get_if<P>(&m.params)) return p->*member;
    shown = P{};
    return shown.*member;
  };
  auto declared = [&] {
    if constexpr (std::is_same_v<T, double>)
      return K::number(std::move(name), std::function<double&(MotionConfig&)>(ref));
    else
      return K::numbers(std::move(name), std::function<std::vector<double>&(MotionConfig&)>(ref));
  }();
  return std::move(declared).only_when(is<P>, "type = \"" + type_name + "\"", 1);
}

std::string method_condition(Method method) { return "method = \"" + std::string(implicit::method_name(method)) + "\""; }

// The pseudo-time iterations of a time-spectral or rotating-frame run, in that method's
// sub-table.
void add_pseudo_time_keys(std::vector<K>& keys, Method method) {
  const std::string table = std::string(implicit::method_name(method)) + ".";
  const std::string never = "below double-precision round-off the criterion is never met and the run goes to "
                            "max_iterations";
  auto only = [method](const MotionConfig& m) { return m.method == method; };
  keys.push_back(K::integer(table + "max_iterations", &MotionConfig::max_iterations).range(Bounds::closed(1, 1000000))
                     .only_when(only, method_condition(method), 3).describe("pseudo-time iterations at most"));
  keys.push_back(K::number(table + "residual_drop", &MotionConfig::residual_drop).range(Bounds::open(0.0, 1.0))
                     .recommend(Recommended::at_least(1e-12, never)).only_when(only, method_condition(method), 3)
                     .describe("converged when the density residual has fallen by this from the first iteration "
                               "(which starts from the converged steady state) ..."));
  // A change of 1 in a coefficient is the size of the coefficients themselves.
  keys.push_back(K::number(table + "load_tolerance", &MotionConfig::loads_tolerance)
                     .range(Bounds::left_open(0.0, 1.0))
                     .recommend(Recommended::within(1e-12, 1e-2, never,
                                                    "loads that move by this much over 20 iterations are not "
                                                    "converged")).only_when(only, method_condition(method), 3)
                     .hash_name("loads_tolerance")
                     .describe("... and none of the coefficients the derivatives use (CN, Cm of every instance for a "
                               "pitch; Cl for a roll) moved by more than this over 20 iterations"));
}

// The explicit run's time scheme by name; `unset` when it falls back to [solver.explicit]'s.
std::string time_scheme_text(const MotionConfig& m, const char* unset) {
  return m.time_integrator ? std::string(solver::time_scheme_name(*m.time_integrator)) : std::string(unset);
}

// α at t = 0, and whether the motion is periodic (a harmonic pitch without roll): what
// the default method and the methods that apply depend on.
double initial_alpha(const MotionConfig& m) {
  if (auto* h = std::get_if<HarmonicPitchConfig>(&m.params)) return h->alpha0_deg * deg;
  if (auto* c = std::get_if<ConstantPitchRateConfig>(&m.params)) return c->alpha_start_deg * deg;
  return std::get<ConstantRollRateConfig>(m.params).alpha_deg * deg;
}
bool periodic(const MotionConfig& m) {
  auto* h = std::get_if<HarmonicPitchConfig>(&m.params);
  return !h || h->roll_rate == 0.0;
}

std::vector<K> method_keys() {
  std::vector<K> keys;
  auto explicit_run = [](const MotionConfig& m) { return m.method == Method::explicit_time; };
  auto always = [](const MotionConfig&) { return true; };
  std::vector<std::string> scheme_names;
  for (const auto& [name, scheme] : solver::time_scheme_choices()) scheme_names.push_back(name);
  keys.push_back(K::choice_text(
                     "explicit.time_integrator", scheme_names, [](const MotionConfig& m) { return time_scheme_text(m, ""); },
                     [](MotionConfig& m, const std::string& t) {
                       for (const auto& [name, scheme] : solver::time_scheme_choices())
                         if (name == t) m.time_integrator = scheme;
                     })
                     .only_when(explicit_run, method_condition(Method::explicit_time), 3)
                     .hash_when(always)
                     .hash_text([](const MotionConfig& m) { return time_scheme_text(m, "solver"); })
                     .shown_default("[solver.explicit]'s")
                     .describe("\"euler\" (the paper's), \"ssp_rk2\", \"ssp_rk3\""));
  // As [solver.explicit] cfl. A fixed Δt of 1e-6 D/c∞ is 1000 times under the level-3
  // CFL step, one of 1 D/c∞ above that of any cell near the body (<= 0.35 D).
  keys.push_back(K::number("explicit.cfl", &MotionConfig::cfl).range(Bounds::closed(0.01, 2.0))
                     .recommend(Recommended::at_most(
                         1.0, "the explicit schemes are unstable above a Courant number of about 1"))
                     .only_when(explicit_run, method_condition(Method::explicit_time), 3).hash_when(always)
                     .shown_default("[solver.explicit]'s")
                     .describe("Δt is fixed for a run: the smallest CFL step over attitudes along the motion, "
                               "rounded down to divide the duration"));
  keys.push_back(K::number("explicit.time_step", &MotionConfig::time_step).range(Bounds::closed(1e-6, 1.0))
                     .only_when(explicit_run, method_condition(Method::explicit_time), 3).hash_when(always)
                     .unit("D/c∞").shown_default("from `cfl`").describe("a fixed Δt instead"));
  keys.push_back(K::choice<Method>("method", &MotionConfig::method,
                                   {{"explicit", Method::explicit_time},
                                    {"dual_time", Method::dual_time},
                                    {"rotating_frame", Method::rotating_frame},
                                    {"time_spectral", Method::time_spectral}})
                     .default_from(
                         [](const MotionConfig& m) {
                           Method fallback = implicit::default_method(m.type(), initial_alpha(m));
                           if (fallback == Method::time_spectral && !periodic(m)) fallback = Method::dual_time;
                           return std::optional<KeyValue>(std::string(implicit::method_name(fallback)));
                         },
                         2)
                     .shown_default("see above")
                     .describe("\"explicit\", \"dual_time\", \"time_spectral\" (harmonic pitch without roll), "
                               "\"rotating_frame\" (roll at α = 0)"));
  auto dual_time = [](const MotionConfig& m) { return m.method == Method::dual_time; };
  keys.push_back(K::number("dual_time.steps_per_period", &MotionConfig::steps_per_period)
                     .range(Bounds::closed(8.0, 1.0e6))
                     .only_when(
                         [](const MotionConfig& m) { return m.method == Method::dual_time && is<HarmonicPitchConfig>(m); },
                         "method = \"dual_time\" and type = \"harmonic_pitch\"", 3).hash_when(dual_time)
                     .describe("physical steps per period"));
  // CPRM reads Cm at the end of a run of a few flow-through times that starts
  // impulsively, so the transient must be resolved in time: on level 0 (M 1.89,
  // q* = −0.002/−0.003, 2° → 0°) 2, 10, 40 steps per degree give Cmq + Cmα̇ −0.9 %,
  // +0.6 %, −0.03 % from the explicit run (docs/performance.md). A steady roll needs few.
  keys.push_back(K::number("dual_time.steps_per_degree", &MotionConfig::steps_per_degree)
                     .range(Bounds::closed(0.01, 1.0e4))
                     .only_when(
                         [](const MotionConfig& m) { return m.method == Method::dual_time && !is<HarmonicPitchConfig>(m); },
                         "method = \"dual_time\" and a constant rate", 3)
                     .default_from(
                         [](const MotionConfig& m) {
                           return std::optional<KeyValue>(is<ConstantPitchRateConfig>(m) ? 40.0 : 1.0);
                         },
                         3)
                     .hash_when(dual_time)
                     .shown_default("40 (CPRM), 1 (CRRM)")
                     .describe("physical steps per degree turned (CPRM resolves its start-up transient: 2, 10, 40 "
                               "give −0.9, +0.6, −0.03 % from explicit on level 0; rec. ≥ 10 for CPRM)"));
  keys.push_back(K::number("dual_time.inner_rate_drop", &MotionConfig::inner_rate_drop)
                     .range(Bounds::open(0.0, 1.0))
                     .off_at_zero()
                     .only_when(dual_time, "method = \"dual_time\"", 3)
                     .hash(HashRule::unless_default)
                     .describe("a step's inner iterations may stop once the density norm of r* is "
                               "below this fraction of the density's rate of change over the last step "
                               "(‖ρⁿ − ρⁿ⁻¹‖/Δt), besides its drop by 1e-2 from the first inner iteration; the "
                               "loads criterion (1e-6) still holds. 0.1 takes the level-1 CPRM from 26 to 6 inner "
                               "iterations per step, Cmq + Cmα̇ moving by 1e-5 (docs/performance.md)"));
  keys.push_back(K::integer("time_spectral.instances", &MotionConfig::instances)
                     .range(Bounds::closed(3, 31), "and odd")
                     .only_when([](const MotionConfig& m) { return m.method == Method::time_spectral; },
                                method_condition(Method::time_spectral), 3).describe("time instances per period"));
  return keys;
}

// The motion's own parameters. Valid: what still is the prescribed motion of a
// projectile; recommended: where the derivative the motion measures is linear in its rate
// (paper Chapter 3 and §4.1). Rates are non-dimensional, x* = xD/(2V).
std::vector<K> parameter_keys(const std::string& harmonic, const std::string& cprm, const std::string& crrm) {
  const Bounds angle = Bounds::closed(-90.0, 90.0);
  const Bounds roll_attitude = Bounds::closed(-360.0, 360.0);
  // An inviscid solution has no leeward separation: beyond ~30° the body vortices, which
  // the Euler equations miss, carry much of the normal force.
  const Recommended attached = Recommended::magnitude_at_most(
      30.0, "the leeward flow separates into body vortices an inviscid solution does not capture");
  // |p*| and |q*| >= 1e-5: a derivative is a load change divided by the rate, and below
  // it the change (Clp·p* ≈ 2e-4, Cmq·q* ≈ 4e-3) sinks towards the solver's convergence
  // level. |p*|, |q*| <= 1: at 1 the body turns a radian while the flow travels half a
  // diameter; faster is a tumble, not the small motion a derivative describes.
  const Bounds rate_range = Bounds::magnitude_in(1e-5, 1.0);
  // The tips of 1 D fins (1.5 D out) move at 3 p* V: at p* = 0.05 a helix of 8.5°, where
  // the fin sections stop being linear in their incidence (Table 4.6 stays at 0.001–0.02).
  const Recommended linear_roll = Recommended::magnitude_at_most(0.05, "the roll damping is no longer linear in p*");
  // A pitch rate q* gives the fins, 4.5 D behind the CG, an induced incidence of
  // 2 q*·4.5: 10° at q* = 0.02 (the largest of the paper's Table 4.5).
  const Recommended linear_pitch = Recommended::magnitude_at_most(
      0.02, "the fins' induced incidence (2 q* x 4.5 D = 10 deg at 0.02) leaves the linear range of Cmq");
  using H = HarmonicPitchConfig;
  using C = ConstantPitchRateConfig;
  using R = ConstantRollRateConfig;
  std::vector<K> keys;
  keys.push_back(
      param("alpha0_deg", &H::alpha0_deg, harmonic).range(angle).recommend(attached).unit("deg").describe("mean α (Eq. 3.1)"));
  // αA >= 0.001°: below, the load oscillation (Cmα·αA ≈ 5e-4) is at the solver's
  // convergence level. The pitch damping is linear to a few degrees (Table 4.4 spans
  // 0.2–3°, insensitive); at 45° the body sweeps through stall.
  keys.push_back(param("amplitude_deg", &H::amplitude_deg, harmonic)
                     .range(Bounds::closed(1e-3, 45.0), "and |`alpha0_deg`| + `amplitude_deg` ≤ 90")
                     .recommend(Recommended::at_most(
                         5.0, "Cmq + Cmalpha-dot is no longer linear in the amplitude (Table 4.4 keeps to 0.2-3 deg)"))
                     .unit("deg").describe("αA"));
  // k = ωD/(2V) in [1e-5, 2]: a period lasts πD/k of flow travel, 1.6 D at k = 2, a
  // sixth of the body; the derivative of a quasi-steady response needs k well under 1
  // (Table 4.3: insensitive over 0.005–0.2). At small k the damping is a small part of
  // the response, k (Cmq + Cmα̇)/Cmα ≈ 13 k on the Basic Finner.
  keys.push_back(param("reduced_frequency", &H::reduced_frequency, harmonic).range(Bounds::closed(1e-5, 2.0))
                     .recommend(Recommended::within(
                         1e-3, 0.2,
                         "the damping is about 1 % of the response at k = 0.001 and a time-marched period lasts "
                         "about 10^6 steps on level 1",
                         "the response is no longer quasi-steady: the derivative depends on k (Table 4.3 keeps to "
                         "0.001-0.2)")).describe("k = ωD/(2V) (Eq. 3.2)"));
  // Periods: a test of the machinery may run a fraction of one; 100 are 30 times the
  // paper's 3 (recommended ≥ 2 for the time-marching methods, from_section).
  keys.push_back(param("periods", &H::periods, harmonic).range(Bounds::closed(0.01, 100.0))
                     .describe("periods run; rec. ≥ 2 for explicit and dual_time (the fit drops `[derive] "
                               "harmonic.skip_periods`)"));
  keys.push_back(param("phi_deg", &H::phi_deg, harmonic).range(roll_attitude).unit("deg").describe("roll attitude"));
  keys.push_back(param("roll_rate", &H::roll_rate, harmonic).range(rate_range).off_at_zero().recommend(linear_roll)
                     .describe("p*: roll at the same time (a composed motion)"));
  keys.push_back(param("alpha_start_deg", &C::alpha_start_deg, cprm).range(angle).recommend(attached).unit("deg")
                     .describe("CPRM from (Eqs. 3.10–3.12) ..."));
  keys.push_back(param("alpha_end_deg", &C::alpha_end_deg, cprm).range(angle, "and ≥ 0.01° from `alpha_start_deg`")
                     .recommend(attached).unit("deg").describe("... to"));
  keys.push_back(param("phi_deg", &C::phi_deg, cprm).range(roll_attitude).unit("deg").describe("roll attitude"));
  keys.push_back(param("rate", &C::rates, cprm)
                     .range(rate_range, "of the sign of `alpha_end_deg` − `alpha_start_deg`").recommend(linear_pitch)
                     .describe("q*, one or a list (one run each, `<name>_1`, `<name>_2`; Eq. 3.13)"));
  keys.push_back(param("alpha_deg", &R::alpha_deg, crrm).range(angle).recommend(attached).unit("deg")
                     .describe("incidence of the roll (Eqs. 3.14–3.17)"));
  // Up to 10 revolutions (recommended below, for the time-marching methods).
  keys.push_back(param("roll_angle_deg", &R::roll_angle_deg, crrm).range(Bounds::closed(0.1, 3600.0)).unit("deg")
                     .describe("angle travelled; rec. [10, 720] for explicit and dual_time (the start-up "
                               "transient; the loads repeat every revolution)"));
  keys.push_back(
      param("phi_start_deg", &R::phi_start_deg, crrm).range(roll_attitude).unit("deg").describe("roll angle at t = 0"));
  keys.push_back(param("rate", &R::rates, crrm).range(rate_range).recommend(linear_roll).describe("p*, one or a list"));
  return keys;
}

}  // namespace

// In the order of the hash text: type, frames, the explicit time step, method, the
// methods' knobs, field_precision, the pseudo-time criteria, the motion's parameters.
const KeyTable<MotionConfig>& motion_keys() {
  static const KeyTable<MotionConfig> table = [] {
    const std::string harmonic = "harmonic_pitch", cprm = "constant_pitch_rate", crrm = "constant_roll_rate";
    std::vector<K> keys;
    keys.push_back(K::choice_text(
                       "type", {harmonic, cprm, crrm},
                       [](const MotionConfig& m) { return std::string(motion_type_name(m.type())); },
                       [](MotionConfig& m, const std::string& t) {
                         if (t == "harmonic_pitch") m.params = HarmonicPitchConfig{};
                         else if (t == "constant_pitch_rate") m.params = ConstantPitchRateConfig{};
                         else m.params = ConstantRollRateConfig{};
                       })
                       .required()
                       .describe("the prescribed motion (paper Chapter 3): harmonic pitch (Eq. 3.1), constant pitch "
                                 "rate (CPRM, Eqs. 3.10–3.12), constant roll rate (CRRM, Eqs. 3.14–3.17)"));
    // A level-1 frame is ≈ 14 MB in single precision: 10 000 frames are 140 GB.
    keys.push_back(K::integer("frames", &MotionConfig::frames).range(Bounds::closed(1, 10000))
                       .recommend(Recommended::at_most(200, "each level-1 frame is about 14 MB"))
                       .describe("explicit, dual_time: solution frames of the time series besides step 0 (every "
                                 "steps/`frames` steps and the last), enough for a picture and a loop; a level-1 "
                                 "frame is ≈ 14 MB in single precision (28 MB in double). A time-spectral series "
                                 "holds its `instances`, a rotating-frame one a single frame (the field is steady in "
                                 "the body frame)"));
    for (K& k : method_keys()) keys.push_back(std::move(k));
    // Frames are for viewing; checkpoints and the steady start stay double.
    keys.push_back(K::choice("field_precision", &MotionConfig::field_precision, solver::field_precision_choices())
                       .hash(HashRule::unless_default)
                       .describe("RealSingle or RealDouble arrays of the frames, fields and moved coordinates (the "
                                 "mesh's own coordinates stay double; checkpoints and the steady start are double "
                                 "and bitwise). Frames are for viewing, and VTK renders in float: single halves "
                                 "them"));
    add_pseudo_time_keys(keys, Method::time_spectral);
    add_pseudo_time_keys(keys, Method::rotating_frame);
    // Read for every method (one case file, several methods); only time marching uses it.
    keys.push_back(K::number("checkpoint_minutes", &MotionConfig::checkpoint_minutes)
                       .range(Bounds::closed(0.0, 1.0e6)).hash(HashRule::never)
                       .describe("wall minutes between checkpoints, `motion_<run>/checkpoint.bin` (0: none), also "
                                 "written on SIGTERM/Ctrl-C: explicit, dual_time after a step (the step, the time "
                                 "levels of the state); time_spectral, rotating_frame after a pseudo-time iteration "
                                 "(every instance's state or the rotating-frame state, the iteration, the CFL ramp, "
                                 "the first residual and the convergence windows of loads). A run that was stopped "
                                 "continues from its last checkpoint when the same command runs again with the same "
                                 "inputs, and writes the files of a run that never stopped (tested byte for byte); "
                                 "changed inputs start afresh, saying why"));
    for (K& k : parameter_keys(harmonic, cprm, crrm)) keys.push_back(std::move(k));
    std::vector<RenamedKey> renamed;
    for (const char* key : {"time_integrator", "cfl", "time_step"})
      renamed.push_back({key, "[{table}.explicit] " + std::string(key)});
    for (const char* key : {"steps_per_period", "steps_per_degree"})
      renamed.push_back({key, "[{table}.dual_time] " + std::string(key)});
    renamed.push_back({"instances", "[{table}.time_spectral] instances"});
    for (const char* key : {"max_iterations", "residual_drop"})
      renamed.push_back({key, "[{table}.time_spectral] or [{table}.rotating_frame] " + std::string(key)});
    renamed.push_back(
        {"loads_tolerance", "[{table}.time_spectral] or [{table}.rotating_frame] load_tolerance"});
    return KeyTable<MotionConfig>{"motion.<name>", std::move(keys), HashForm{"", ";", false}, std::move(renamed)};
  }();
  return table;
}

MotionConfig MotionConfig::from_section(Section s, std::string name) {
  MotionConfig m;
  m.name = std::move(name);
  read_keys(s, motion_keys(), m);
  if (auto* h = std::get_if<HarmonicPitchConfig>(&m.params)) {
    if (std::abs(h->alpha0_deg) + h->amplitude_deg > 90.0) s.fail("amplitude_deg", "|alpha0_deg| + amplitude_deg <= 90");
  } else if (auto* c = std::get_if<ConstantPitchRateConfig>(&m.params)) {
    const double delta = c->alpha_end_deg - c->alpha_start_deg;
    // A travel under 0.01° lasts a few tens of steps of the start-up transient: nothing
    // to read.
    if (!(std::abs(delta) >= 0.01)) s.fail("alpha_end_deg", "a value at least 0.01 deg from alpha_start_deg");
    for (double q : c->rates)
      if (!(q * delta > 0.0))
        s.fail("rate", std::string("rates q* of the sign of alpha_end_deg - alpha_start_deg (") +
                           (delta > 0 ? "> 0" : "< 0") + ")");
  }
  if (!implicit::method_applies(m.method, m.type(), initial_alpha(m)) ||
      (m.method == Method::time_spectral && !periodic(m)))
    s.fail("method", m.method == Method::rotating_frame
                         ? "\"explicit\" or \"dual_time\" (\"rotating_frame\" needs a constant_roll_rate at alpha_deg = 0)"
                         : "\"explicit\" or \"dual_time\" (\"time_spectral\" needs a harmonic_pitch with roll_rate = 0)");
  if (m.method == Method::explicit_time || m.method == Method::dual_time) {
    // A harmonic fit drops [derive] harmonic.skip_periods (1) start-up periods and needs
    // a whole one after them.
    if (auto* h = std::get_if<HarmonicPitchConfig>(&m.params); h && s.has("periods"))
      s.warn_outside("periods", h->periods,
                     Recommended::at_least(2.0, "after the start-up period ([derive] harmonic.skip_periods = 1) less "
                                                "than one period is left to fit"));
    // The first degrees of a roll are the start-up transient ([derive] roll.skip_deg = 10
    // drops them); the fin passages repeat every 360°/n, so beyond two revolutions a run
    // only gets longer.
    if (auto* r = std::get_if<ConstantRollRateConfig>(&m.params); r && s.has("roll_angle_deg"))
      s.warn_outside("roll_angle_deg", r->roll_angle_deg,
                     Recommended::within(10.0, 720.0,
                                         "the run ends inside the start-up transient ([derive] roll.skip_deg = 10)",
                                         "the loads repeat every revolution: more only take longer"));
  }
  if (m.method == Method::dual_time && std::holds_alternative<ConstantPitchRateConfig>(m.params)) {
    Section dual_time = s.sub("dual_time");
    if (dual_time.has("steps_per_degree"))
      dual_time.warn_outside("steps_per_degree", m.steps_per_degree,
                             Recommended::at_least(10.0, "the start-up transient is not resolved (2 and 10 steps per "
                                                         "degree miss the explicit Cmq + Cmalpha-dot by 0.9 and 0.6 %)"));
  }
  if (m.method == Method::time_spectral && m.instances % 2 == 0)
    s.sub("time_spectral").fail("instances", "an odd number of time instances (3, 5, 7, ...)");
  return m;
}

std::string MotionConfig::canonical() const { return "name=" + name + ";" + canonical_text(motion_keys(), *this); }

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
