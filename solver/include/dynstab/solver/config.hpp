// Typed configuration of the solver stage: the [flow] and [solver] tables of a case file,
// validated once when parsed (errors name the file and key and list the valid choices).
// Every key is declared once, in flow_keys() and solver_keys() (dynstab/case_schema.hpp):
// the README's key tables are generated from those declarations.
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <utility>

#include "dynstab/case_file.hpp"
#include "dynstab/case_schema.hpp"
#include "dynstab/solver/field_precision.hpp"
#include "dynstab/solver/flux.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/limiters.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::solver {

/// [flow]: the free stream and the body's static attitude. Only mach, alpha_deg, phi_deg
/// and gamma change the non-dimensional solution; pressure_pa and temperature_k (and the
/// geometry's diameter_m) only scale dimensional outputs.
struct FlowConfig {
  double mach = 0.0;             // free-stream Mach number, > 0 (required)
  double alpha_deg = 0.0;        // angle of attack, nose up, [−90, 90]
  double phi_deg = 0.0;          // roll angle about the forward body axis, [−360, 360]
  double pressure_pa = 101325.0; // p∞, > 0
  double temperature_k = 288.15; // T∞, > 0
  double gamma = 1.4;            // ratio of specific heats, > 1

  static FlowConfig from_section(Section section);
  std::string canonical() const;
  /// Canonical text of what the non-dimensional solution depends on (the steady and
  /// motion task hashes): mach, alpha_deg, phi_deg, gamma; not pressure_pa, temperature_k.
  std::string nondimensional_canonical() const;
  FreeStream free_stream() const { return {mach, Gas{gamma}}; }
  Dimensional dimensional(double diameter_m) const {
    return {pressure_pa, temperature_k, gamma, 287.05, diameter_m};
  }
};

/// How the steady solution is converged: "implicit" (LU-SGS pseudo-time iterations with a
/// CFL ramp, dynstab/implicit/steady.hpp, the default: the same converged loads as explicit
/// local time stepping, tests/implicit) or "explicit" (time_integrator at cfl, local time
/// steps). The solver library runs the explicit update itself; the implicit one is plugged
/// in by the caller (SteadyInputs::update), so that the solver does not depend on it.
enum class SteadyMethod { implicit, explicit_time };
std::string_view steady_method_name(SteadyMethod method);

/// [solver]: scheme, time integration, convergence and output of the steady solution.
/// Cells per LU-SGS block by default (dynstab/implicit/lusgs.hpp). 16 384 until the
/// level-2 wake showed that so many blocks (71 there) make the sweep amplify a mode of the
/// base wake; 262 144 (5 blocks on level 2) converges it like one block
/// (docs/performance.md "LU-SGS blocks").
inline constexpr std::int64_t default_lusgs_block_cells = 262144;

/// The first-order flux LU-SGS's operator linearises (dynstab/implicit/lusgs.hpp).
enum class LuSgsOperator { rusanov, central_upwind };

struct SolverConfig {
  Scheme scheme;                                 // flux = "knp" | "kt"; limiter = "minmod" | ...
  // "implicit" | "explicit". The case file's default is implicit; this struct's is explicit,
  // the one the solver library runs without the implicit update, with the defaults below
  // (with steady_method = "implicit" the case file's max_iterations, load_window and
  // print_interval default to 1000, 20 and 10).
  SteadyMethod steady_method = SteadyMethod::explicit_time;
  TimeScheme time_integrator = TimeScheme::ssp_rk2;  // "euler" | "ssp_rk2" | "ssp_rk3"
  double cfl = 0.8;                   // Courant number, (0, 2]
  bool local_time_stepping = true;    // per-cell Δt (steady solutions only)
  std::int64_t max_steps = 20000;     // ≥ 1 (steps, or implicit iterations: default 1000)
  double residual_drop = 1e-3;        // converged when the density residual (L2) has fallen
                                      // by this factor from its first value (0: off) ...
  double load_tolerance = 1e-4;       // ... and no coefficient moved by more than this over
                                      // the last load_window steps (0: off)
  std::int64_t load_window = 500;     // steps, ≥ 1 (implicit iterations: default 20)
  double freeze_limiter_drop = 0.0;   // > 0: freeze the limiter once the density residual has
                                      // fallen by this (LimiterFreeze), to converge
                                      // past its switching; 0: live limiter throughout
  int newton_krylov = 0;              // implicit only: > 0 switches the iterations to Newton–
                                      // Krylov with this many Krylov vectors (GMRES, LU-SGS
                                      // preconditioned; dynstab/implicit/krylov.hpp) ...
  double newton_krylov_drop = 1e-3;   // ... once the density residual has fallen by this ...
  std::int64_t newton_krylov_after = 100;  // ... or after this many iterations
  std::int64_t lusgs_block_cells = default_lusgs_block_cells;  // implicit: cells per LU-SGS block (swept
                                      // concurrently, coupled through the previous half-sweep);
                                      // 0: one block (a sequential sweep: level 2 at α 0 needs
                                      // it, docs/performance.md "LU-SGS blocks")
  double lusgs_line_aspect = 0.0;     // implicit: 0 point sweeps; > 1 line-implicit sweeps along
                                      // the cells whose largest face is this many times their
                                      // smallest (dynstab/implicit/cell_lines.hpp)
  LuSgsOperator lusgs_operator = LuSgsOperator::central_upwind;  // implicit: the operator's flux
  int threads = 0;                    // OpenMP threads; 0: the pipeline's share / all cores
  std::int64_t output_interval = 1000;  // write solution.cgns and forces.csv every N steps
  std::int64_t print_interval = 100;    // progress line every N steps (implicit: 10)
  double checkpoint_minutes = 10.0;   // wall minutes between the steady solve's checkpoints (0: none)
  bool restart = false;               // continue from the solution.cgns in the output folder
  // solution.cgns's FlowSolution, for viewing ("single" | "double"); its RestartState, the
  // state a restart and the motions start from, is double whatever this says. In
  // canonical() only when "double", so the hashes of cases without the key stay.
  FieldPrecision field_precision = FieldPrecision::real_single;

  static SolverConfig from_section(Section section);
  std::string canonical() const;
};

/// The case-file names of the time schemes and of the field precisions, as the [solver]
/// and [motion] tables take them.
const std::vector<std::pair<std::string, TimeScheme>>& time_scheme_choices();
const std::vector<std::pair<std::string, FieldPrecision>>& field_precision_choices();

/// The declarations of the [flow] and [solver] keys.
const KeyTable<FlowConfig>& flow_keys();
const KeyTable<SolverConfig>& solver_keys();

}  // namespace dynstab::solver
