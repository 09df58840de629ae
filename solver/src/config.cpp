// [flow] and [solver] case-file tables (dynstab/solver/config.hpp): one declaration per key
// (dynstab/case_schema.hpp), read, hashed and documented from it.
#include "dynstab/solver/config.hpp"

#include <functional>
#include <string>

namespace dynstab::solver {

const std::vector<std::pair<std::string, TimeScheme>>& time_scheme_choices() {
  static const std::vector<std::pair<std::string, TimeScheme>> choices = [] {
    std::vector<std::pair<std::string, TimeScheme>> out;
    for (std::size_t i = 0; i < std::size(time_scheme_names); ++i)
      out.emplace_back(time_scheme_names[i], static_cast<TimeScheme>(i));
    return out;
  }();
  return choices;
}

const std::vector<std::pair<std::string, FieldPrecision>>& field_precision_choices() {
  static const std::vector<std::pair<std::string, FieldPrecision>> choices = {
      {"single", FieldPrecision::real_single}, {"double", FieldPrecision::real_double}};
  return choices;
}

namespace {

// Below double-precision round-off a convergence criterion is never met.
const std::string unreachable = "below double-precision round-off the criterion is never met and the solve runs to "
                                "max_iterations";

bool implicit_method(const SolverConfig& c) { return c.steady_method == SteadyMethod::implicit; }

// A count whose default is the steady method's (read after steady_method).
std::function<std::optional<KeyValue>(const SolverConfig&)> by_method(std::int64_t implicit, std::int64_t explicit_) {
  return [implicit, explicit_](const SolverConfig& c) {
    return std::optional<KeyValue>(implicit_method(c) ? implicit : explicit_);
  };
}

// Keys of earlier versions: refused, naming their new place.
std::vector<RenamedKey> renamed_solver_keys() {
  std::vector<RenamedKey> out{{"max_steps", "max_iterations"}};
  for (const auto& moved : {moved_into("explicit", {"time_integrator", "cfl", "local_time_stepping"}),
                            moved_into("implicit", {"newton_krylov", "newton_krylov_drop",
                                                                            "newton_krylov_after", "lusgs_block_cells",
                                                                            "lusgs_line_aspect"})})
    out.insert(out.end(), moved.begin(), moved.end());
  return out;
}

}  // namespace

const KeyTable<FlowConfig>& flow_keys() {
  using K = Key<FlowConfig>;
  // An inviscid solution has no leeward separation: beyond ~30° the body vortices, which
  // the Euler equations miss, carry much of the normal force.
  const Recommended attached = Recommended::magnitude_at_most(
      30.0, "the leeward flow separates into body vortices an inviscid solution does not capture");
  static const KeyTable<FlowConfig> table{
      "flow",
      {
          // Mach 0.3–6: below 0.3 the flow is incompressible, where a density-based
          // central-upwind scheme's dissipation (scaled by the sound speed, not the flow
          // speed) swamps the solution and the far field at 45 D is too close for the slow
          // subsonic decay of the disturbance; above 6 the shock layer's stagnation
          // temperature (≈ 2400 K from 288 K) dissociates oxygen, outside the calorically
          // perfect gas. Recommended 0.7–5: the paper's validation starts at 0.8 (Table
          // 4.1), and from Mach 5 (T0 ≈ 1700 K) vibrational excitation already changes γ.
          K::number("mach", &FlowConfig::mach).required().range(Bounds::closed(0.3, 6.0))
              .recommend(Recommended::within(
                  0.7, 5.0,
                  "subsonic flow this slow is outside the validated range (from Mach 0.8) and the central-upwind "
                  "dissipation grows as 1/M",
                  "the perfect gas (gamma = 1.4) ignores the shock layer's vibrational excitation"))
              .describe("free-stream Mach number: free stream (M, 0, 0)·c∞ in the inertial frame"),
          K::number("alpha_deg", &FlowConfig::alpha_deg).range(Bounds::closed(-90.0, 90.0)).recommend(attached)
              .unit("deg")
              .describe("angle of attack, nose up: the body turned by R_y(α) (free stream M(cos α, 0, sin α) in "
                        "body axes)"),
          K::number("phi_deg", &FlowConfig::phi_deg).range(Bounds::closed(-360.0, 360.0)).unit("deg")
              .describe("roll about the forward body axis, R = R_y(α)·R_x(−φ)"),
          // Dimensional outputs only. 1 Pa is the ~80 km altitude where the continuum model
          // ends (mean free path ~ mm), 10 MPa above any tunnel's static pressure; 20 K is
          // below the coldest hypersonic test section, 2000 K a free stream where oxygen
          // dissociates.
          K::number("pressure_pa", &FlowConfig::pressure_pa).range(Bounds::closed(1.0, 1.0e7))
              .recommend(Recommended::at_least(
                  1000.0, "below the pressure at 30 km altitude (1.2 kPa): a value in kPa or bar?")).unit("Pa")
              .describe("p∞ (dimensional output only)"),
          K::number("temperature_k", &FlowConfig::temperature_k).range(Bounds::closed(20.0, 2000.0))
              .recommend(Recommended::within(100.0, 400.0,
                                             "colder than a supersonic tunnel's test section (107 K at Mach 3 from "
                                             "300 K)",
                                             "hotter than the atmosphere or a tunnel's free stream")).unit("K")
              .describe("T∞ (dimensional output only)"),
          // Every gas has 1 < γ <= 5/3 (monatomic; 1.67 as typed); the heaviest in use (SF6,
          // refrigerants) have γ ≈ 1.1, so 1.05 leaves them room.
          K::number("gamma", &FlowConfig::gamma).range(Bounds::closed(1.05, 1.67))
              .describe("ratio of specific heats (5/3: monatomic)"),
      },
      HashForm{"flow ", " ", false}};
  return table;
}

FlowConfig FlowConfig::from_section(Section s) { return read_config(s, flow_keys()); }

std::string FlowConfig::canonical() const { return canonical_text(flow_keys(), *this); }

std::string FlowConfig::nondimensional_canonical() const {
  return canonical_text(flow_keys(), *this, {"pressure_pa", "temperature_k"});
}

const KeyTable<SolverConfig>& solver_keys() {
  using K = Key<SolverConfig>;
  const std::string implicit_only = "steady_method = \"implicit\"";
  // Step and iteration counts have ceilings that no solve here needs (a level-1 explicit
  // steady solve takes 20 000 steps, an implicit one 1000), so a typo cannot start a run
  // of months.
  const Bounds count = Bounds::closed(1, 10000000);
  static const KeyTable<SolverConfig> table{
      "solver",
      {
          K::choice<FluxScheme>("flux", [](SolverConfig& c) -> FluxScheme& { return c.scheme.flux; },
                                {{"knp", FluxScheme::knp}, {"kt", FluxScheme::kt}})
              .describe("\"knp\" (Kurganov–Noelle–Petrova, paper Eqs. 2.6–2.10) or \"kt\" (Kurganov–Tadmor)"),
          K::choice<Limiter>("limiter", [](SolverConfig& c) -> Limiter& { return c.scheme.limiter; },
                             {{"minmod", Limiter::minmod},
                              {"van_leer", Limiter::van_leer},
                              {"van_albada", Limiter::van_albada},
                              {"superbee", Limiter::superbee},
                              {"none", Limiter::none}})
              .describe("slope limiter of the reconstruction; \"none\": unlimited linear"),
          K::choice("steady_method", &SolverConfig::steady_method,
                    {{"implicit", SteadyMethod::implicit}, {"explicit", SteadyMethod::explicit_time}})
              .default_from([](const SolverConfig&) { return std::optional<KeyValue>("implicit"); }, 0)
              .describe("\"implicit\": LU-SGS pseudo-time iterations, CFL ramp 5 → 10⁴ (the same converged loads "
                        "as explicit local time stepping, tested); \"explicit\": `explicit.time_integrator` at "
                        "`explicit.cfl` with local time steps"),
          K::choice("explicit.time_integrator", &SolverConfig::time_integrator, time_scheme_choices())
              .describe("\"euler\" (the paper's), \"ssp_rk2\", \"ssp_rk3\": the explicit steady solve, and the "
                        "explicit motions' default"),
          // The explicit schemes are stable to a Courant number of about 1 (forward Euler
          // rings above 0.5, docs/theory.md); below 0.01 a solve takes 100 times the steps.
          K::number("explicit.cfl", &SolverConfig::cfl).range(Bounds::closed(0.01, 2.0))
              .recommend(Recommended::at_most(
                  1.0, "the explicit schemes are unstable above a Courant number of about 1"))
              .describe("Courant number ½Δt Σ_f λ_f|S_f|/V (rhoCentralFoam's), as `explicit.time_integrator`; "
                        "also the explicit motions' default"),
          K::boolean("explicit.local_time_stepping", &SolverConfig::local_time_stepping)
              .describe("per-cell Δt (explicit steady solve); false: one global Δt, time-accurate"),
          K::integer("max_iterations", &SolverConfig::max_steps).range(count).default_from(by_method(1000, 20000), 1)
              .shown_default("1000 (explicit: 20000)").hash_name("max_steps")
              .describe("implicit iterations, or explicit steps, at most"),
          K::number("residual_drop", &SolverConfig::residual_drop).range(Bounds::open(0.0, 1.0)).off_at_zero()
              .recommend(Recommended::at_least(1e-12, unreachable))
              .describe("converged when L2(dρ/dt) has fallen by this factor from its first value (on the level-1 "
                        "Basic Finner it levels off at 4–7e-4: the wakes keep moving), and ..."),
          // A change of 1 in a coefficient is the size of the coefficients themselves.
          K::number("load_tolerance", &SolverConfig::load_tolerance).range(Bounds::left_open(0.0, 1.0)).off_at_zero()
              .recommend(Recommended::within(1e-12, 1e-2, unreachable,
                                             "loads that move by this much over the window are not converged"))
              .describe("... no coefficient moved by more than this over the last `load_window` iterations; "
                        "not both 0"),
          K::integer("load_window", &SolverConfig::load_window).range(count).default_from(by_method(20, 500), 1)
              .shown_default("20 (explicit: 500)").describe("iterations or steps"),
          K::number("freeze_limiter_drop", &SolverConfig::freeze_limiter_drop).range(Bounds::open(0.0, 1.0))
              .off_at_zero().hash(HashRule::unless_default)
              .describe("freeze the limiter's values once L2(dρ/dt) has fallen by this factor, so that the "
                        "residual can fall past minmod's limit cycle (≈ 2e-7 on the Basic Finner); 1e-5 takes "
                        "level 0 to 8 orders with the loads unchanged to 1e-7 (`docs/performance.md` §8.1)"),
          K::integer("implicit.newton_krylov", &SolverConfig::newton_krylov).range(Bounds::closed(1, 200))
              .off_at_zero().only_when(implicit_method, implicit_only, 1)
              .hash_when([](const SolverConfig& c) { return c.newton_krylov > 0; })
              .describe("switch the iterations to Newton–Krylov (matrix-free GMRES with this many Krylov vectors, "
                        "preconditioned by the LU-SGS solve, on the finite-difference Jacobian of the "
                        "second-order residual) ..."),
          K::number("implicit.newton_krylov_drop", &SolverConfig::newton_krylov_drop).range(Bounds::open(0.0, 1.0))
              .only_when(implicit_method, implicit_only, 1)
              .hash_when([](const SolverConfig& c) { return c.newton_krylov > 0; })
              .describe("... once L2(dρ/dt) has fallen by this factor ..."),
          K::integer("implicit.newton_krylov_after", &SolverConfig::newton_krylov_after).range(count)
              .only_when(implicit_method, implicit_only, 1)
              .hash_when([](const SolverConfig& c) { return c.newton_krylov > 0; })
              .describe("... or after this many iterations, whichever comes first. The limiter is frozen at the "
                        "switch, or at `freeze_limiter_drop` when that is set (the Newton iterations then run on "
                        "the live limiter until it). Set `freeze_limiter_drop` with it: frozen at the switch (a "
                        "drop of 1e-3) the level-1 steady state stalls at 7e-6 with CA 0.24 % from the state "
                        "frozen at 1e-4 (`docs/performance.md` §8.4); 1e-5 suits level 0, 1e-4 level 1, 3e-5 "
                        "level 2. It takes levels 0 and 1 to 8 orders in 75 and 125 iterations, and on level 2 "
                        "(default 90 D mesh) it reaches 8 orders in 196 iterations with "
                        "`implicit.lusgs_block_cells = 0` and `freeze_limiter_drop = 3e-5` (`docs/performance.md` "
                        "§8.3–8.4). Each iteration costs about `newton_krylov` residual evaluations and LU-SGS "
                        "solves, and `newton_krylov` + 2 solution-sized vectors of memory"),
          K::integer("implicit.lusgs_block_cells", &SolverConfig::lusgs_block_cells)
              .range(Bounds::closed(0, 1000000000)).hash(HashRule::unless_default)
              .describe("cells per LU-SGS block, for the steady start and the pseudo-time iterations of "
                        "`dual_time`, `time_spectral` and `rotating_frame` motions. The blocks are swept "
                        "concurrently, each taking its neighbours' couplings from the previous half-sweep, so the "
                        "result does not depend on the thread count; 0: one block, a sequential sweep. Small "
                        "blocks make the sweep amplify the base wake: on level 2 at α 0 blocks of 16384 cells let "
                        "the residual rise back to 0.3, blocks of 262144 converge it like one block "
                        "(`docs/performance.md` §8.2)"),
          K::number("implicit.lusgs_line_aspect", &SolverConfig::lusgs_line_aspect)
              .range(Bounds{1.0, 1.0e6, true, false}).off_at_zero().hash(HashRule::unless_default)
              .describe("as `implicit.lusgs_block_cells`: 0 sweeps cell by cell (point Gauss–Seidel); > 1 sweeps "
                        "line by line, solving exactly along lines of cells whose largest face is at least this "
                        "many times their smallest (the stretched cells of the wake, radially; "
                        "`docs/performance.md` §8.6), with `implicit.lusgs_operator = \"rusanov\"`. With 4 the "
                        "steady solves took a third fewer iterations on levels 0 and 1 than the Rusanov split's "
                        "point sweeps but 1.2–1.3× the CPU time, hence off by default"),
          K::choice("implicit.lusgs_operator", &SolverConfig::lusgs_operator,
                    {{"rusanov", LuSgsOperator::rusanov}, {"central_upwind", LuSgsOperator::central_upwind}})
              .hash(HashRule::unless_default)
              .describe("the first-order flux the LU-SGS operator of every implicit solve linearises: "
                        "\"central_upwind\", the residual's own first-order KNP flux with its wave speeds frozen "
                        "(each acoustic wave at its own speed below M 1; a 5×5 diagonal block solved in closed "
                        "form, point sweeps only); \"rusanov\", every wave at the fastest one's speed (a scalar "
                        "diagonal; the line-implicit sweeps' operator). Below M 1.2 the former takes the loads "
                        "in 1.3–2.7× fewer iterations at about 1.3× the cost of one, the same derivatives within "
                        "0.007 % (`docs/performance.md` §8.9)"),
          K::integer("threads", &SolverConfig::threads).range(Bounds::closed(0, 4096)).hash(HashRule::never)
              .describe("OpenMP threads; 0: the pipeline's share of `--threads`"),
          K::integer("output_interval", &SolverConfig::output_interval).range(count).hash(HashRule::never)
              .describe("write `solution.cgns` and `forces.csv` every N iterations (and at the end)"),
          K::integer("print_interval", &SolverConfig::print_interval).range(count).default_from(by_method(10, 100), 1)
              .shown_default("10 (explicit: 100)").hash(HashRule::never)
              .describe("progress line (residual, CA, CN, Cm, load change, seconds per iteration, time left) every "
                        "N iterations; the time left is estimated from the slower of the last 10 and the last 3 "
                        "lines' rates and the last 3 lines' cost per iteration (until `max_iterations` when a "
                        "criterion is not falling)"),
          K::number("checkpoint_minutes", &SolverConfig::checkpoint_minutes).range(Bounds::closed(0.0, 1.0e6))
              .hash(HashRule::never)
              .describe("wall minutes between the steady solve's checkpoints, `steady/steady_checkpoint.bin` (the "
                        "state, the iteration, the residual the drop is measured from, the implicit iterations' "
                        "CFL ramp and Newton–Krylov switch, and the state a frozen limiter was recorded at), also "
                        "written on SIGTERM/Ctrl-C (0: only then). A solve that was stopped continues from it when "
                        "the same command runs again with the same inputs (changed inputs start afresh, saying "
                        "why) and removes it when it ends"),
          K::boolean("restart", &SolverConfig::restart)
              .describe("continue from the `steady/solution.cgns` already in the output folder (a new solve from "
                        "that state: the CFL ramp starts again and the residual drop is measured from its first "
                        "iteration; to continue a stopped solve exactly, run the same command again instead)"),
          K::choice("field_precision", &SolverConfig::field_precision, field_precision_choices()).hash(HashRule::unless_default)
              .describe("the RealSingle or RealDouble arrays of `solution.cgns`'s `FlowSolution`, which is for "
                        "viewing. Its `RestartState`, what a restart and the motions start from, is double "
                        "(bitwise) either way"),
      },
      HashForm{"solver ", " ", false},
      renamed_solver_keys()};
  return table;
}

SolverConfig SolverConfig::from_section(Section s) {
  SolverConfig c;
  read_keys(s, solver_keys(), c);
  if (c.residual_drop == 0.0 && c.load_tolerance == 0.0)
    s.fail("residual_drop", "a convergence criterion: residual_drop and load_tolerance cannot both be 0");
  return c;
}

std::string_view steady_method_name(SteadyMethod method) {
  return method == SteadyMethod::implicit ? "implicit" : "explicit";
}

std::string SolverConfig::canonical() const { return canonical_text(solver_keys(), *this); }

}  // namespace dynstab::solver
