// Wall time to the same derivative by the explicit reference and the fast paths:
// Cmq + Cmα̇ (and Cmα) of harmonic pitch by explicit time stepping, BDF2 dual
// time and time-spectral; Clp of constant roll rate by explicit CRRM, dual-time CRRM and
// the steady rotating frame. Not a test: prints a table (docs/performance.md).
//
//   bench_implicit [--level L] [--mach M] [--k K] [--amplitude-deg A] [--periods P]
//                  [--p-star P] [--roll-deg R] [--cg X] [--cfl C] [--scheme euler|ssp_rk2|ssp_rk3]
//                  [--explicit-max-steps N] [--spp N,N,..] [--steps-per-deg X,X,..]
//                  [--instances N,N,..] [--only steady|pitch|roll] [--threads T] [--verbose]
//                  [--sweeps N] [--beta B] [--block N] [--lines ASPECT] [--operator rusanov|central_upwind]
//                  [--cfl-max C] [--residual-drop R]
//                  [--max-iterations N] [--max-inner N]
//                  [--limiter minmod|van_leer|van_albada|superbee|none] [--freeze-limiter DROP] [--residual-map] [--jacobian-check]
//                  [--freeze-at-iteration N] [--newton-krylov VECTORS] [--newton-krylov-after N]
//                  [--newton-krylov-drop R] [--krylov-forcing F] [--krylov-perturbation E]
//                  [--explicit-from-time-spectral PERIODS]
//                  [--watch-own-loads] [--sweep-alignment] [--downstream-length L] [--wake-max-spacing S]
//                  [--campaign DIR] [--checkpoint-minutes M]
//
// The Basic Finner mesh of level L is built in memory by the mesher (dynstab::mesher).
// Every method starts from the same implicit steady state at α = 0 (timed separately).
// The explicit and dual-time runs are the library's motion runs (motion::run_motion, as the
// solver's motion stage runs them) of its motions (dynstab/motion.hpp). The explicit run takes
// Δt at Courant number C, rounded to whole steps per T/100 (pitch) or to divide the roll
// time; with --explicit-max-steps it stops early and its wall time to the end of the motion
// is extrapolated from the time per step (marked "extrapolated"). The dual-time runs' inner
// iterations are the library's but for --max-inner and the LU-SGS options (--sweeps, --beta,
// --block, --lines): --inner-drop, --inner-cfl, --inner-loads and --extra-inner, which set
// criteria its motion runs do not take, are refused.
// Derivatives come from the last period (pitch: Fourier, paper Eq. 3.9) and the last
// rolling moment (Clp = C̄l/p*, Eq. 3.17). --explicit-from-time-spectral P replaces the
// explicit pitch run from the steady state by one over P periods from the first
// time-spectral solution's instance at t = 0 (it checks that solution against the explicit
// scheme without the start-up transient: one period from the steady state is 3.5 % off on
// level 0). --campaign DIR keeps a run that outlasts one invocation: the steady state, the first
// time-spectral solution (instance 0 and its table row) and of each explicit run the motion
// run's checkpoint (every --checkpoint-minutes, 0: none) and load history, then its wall and
// CPU seconds once finished, are saved in DIR, and the same command run again loads them
// instead of recomputing, the explicit run continuing from its checkpoint. Its wall time is
// the sum over the invocations; its CPU time, which the checkpoint does not keep, that of the
// last invocation per step times the steps.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "dynstab/atomic_file.hpp"
#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/rotating_frame.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/implicit/time_spectral.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/mesher.hpp"
#include "dynstab/motion_run.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/steady.hpp"
#include "dynstab/solver/time_integrator.hpp"

using namespace dynstab;
using namespace dynstab::implicit;
using solver::RigidFrame;
using solver::State;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// Process CPU seconds (all threads): robust to other jobs on a shared machine.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
constexpr double deg = std::numbers::pi / 180.0;

struct Options {
  int level = 0;
  double mach = 1.89, k = 0.1, amplitude_deg = 1.0, periods = 2.0;
  double p_star = 0.01, roll_deg = 45.0, cg = 5.5, cfl = 0.5;
  solver::TimeScheme scheme = solver::TimeScheme::euler;
  long explicit_max_steps = 0;
  std::vector<double> spp{100, 50, 25};  // dual-time steps per period
  std::vector<double> steps_per_deg{1, 0.5};
  std::vector<int> instances{3, 5, 7};
  std::string only;
  int threads = 0;
  bool verbose = false;
  // Fast-path settings (defaults: the library's). The dual-time runs are motion runs, whose
  // settings fix the inner iterations' limit and smoother only.
  SteadySettings steady;
  motion::RunSettings dual;
  // Extra loads tolerances for the time-spectral and rotating-frame solves.
  std::vector<double> extra_loads;
  solver::Scheme scheme_space;  // flux and limiter (solver defaults)
  bool residual_map = false;  // print where the steady result's density residual is
  bool jacobian_check = false;  // check the finite-difference Jacobian products at the result
  double downstream_length = 0.0;  // mesher's nose-to-outlet length, D (0: its default)
  double wake_max_spacing = -1.0;  // mesher's largest wake spacing, D (< 0: its default)
  bool sweep_alignment = false;  // print how the cell order follows the free stream, then stop
  bool watch_own_loads = false;  // time-spectral/rotating frame: converged when CN, Cm / Cl alone are steady
  int explicit_steady = 0;  // > 0: also converge the steady start by explicit LTS, at most this many steps
  int explicit_from_time_spectral = 0;  // > 0: the explicit pitch run over this many periods from the time-spectral solution
  int freeze_at_iteration = 0;  // > 0: freeze the limiter after this steady iteration (diagnosis)
  // A long run over several invocations: the steady state, the first time-spectral solution
  // (state of instance 0 and its row) and the explicit runs' checkpoints live in this folder
  // and are picked up again by the same command (empty: none).
  std::string campaign;
  double checkpoint_minutes = 10.0;  // campaign: wall minutes between explicit checkpoints
};

std::vector<double> parse_list(const char* s) {
  std::vector<double> v;
  for (const char* p = s; *p;) {
    char* end = nullptr;
    v.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = (*end == ',' || *end == ':') ? end + 1 : end;
  }
  return v;
}

// A campaign file: a tag line, n_cells, then the state's five arrays and `extra` doubles,
// in native byte order; written atomically.
void save_state(const std::string& path, const std::string& tag, const State& u, const std::vector<double>& extra) {
  std::string bytes = tag + "\n" + std::to_string(u.size()) + " " + std::to_string(extra.size()) + "\n";
  for (const auto* v : u.vars()) bytes.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
  bytes.append(reinterpret_cast<const char*>(extra.data()), extra.size() * sizeof(double));
  write_file_atomic(path, bytes);
}

// Loads a campaign file of this tag and cell count into u and extra; false if there is none
// (or it is of another run: a different tag or mesh).
bool load_state(const std::string& path, const std::string& tag, State& u, std::vector<double>& extra) {
  if (!std::filesystem::exists(path)) return false;
  const std::string bytes = read_file(path);
  const std::size_t a = bytes.find('\n'), b = bytes.find('\n', a + 1);
  if (a == std::string::npos || b == std::string::npos || bytes.substr(0, a) != tag) return false;
  long cells = 0, n_extra = 0;
  if (std::sscanf(bytes.c_str() + a + 1, "%ld %ld", &cells, &n_extra) != 2 || cells != u.size()) return false;
  const std::size_t n = static_cast<std::size_t>(cells), need = (5 * n + static_cast<std::size_t>(n_extra)) * sizeof(double);
  if (bytes.size() != b + 1 + need) return false;
  const char* p = bytes.data() + b + 1;
  for (auto* v : u.vars()) std::memcpy(v->data(), p, n * sizeof(double)), p += n * sizeof(double);
  extra.resize(static_cast<std::size_t>(n_extra));
  std::memcpy(extra.data(), p, extra.size() * sizeof(double));
  return true;
}

struct Row {
  std::string method, setting;
  double seconds = 0, cpu = 0;
  bool extrapolated = false;
  double value = NAN, value2 = NAN;  // Cmq + Cmα̇ and Cmα, or Clp
  std::string cost;
};

std::vector<double> last_period(const std::vector<double>& cm, int spp) {
  return {cm.end() - spp - 1, cm.end() - 1};  // samples t = (P−1)T .. PT − T/spp
}

// Index k of the band [edges[k], edges[k+1]) that holds v (the last band also takes what
// lies beyond its upper edge); edges ascending.
template <std::size_t N>
int band_of(double v, const double (&edges)[N]) {
  int k = 0;
  while (k < static_cast<int>(N) - 2 && v >= edges[k + 1]) ++k;
  return k;
}

// --sweep-alignment: how the cell order follows the free stream, and the cells' aspect, by
// x band and radius (docs/performance.md, the level-2 Newton–Krylov stall).
void print_sweep_alignment(const solver::FvMesh& mesh, double line_aspect) {
  // Share of the streamwise interior faces (|n_x| > 0.7) whose upstream cell comes first in
  // the cell order: the forward Gauss-Seidel half-sweep carries a supersonic disturbance
  // across those in one pass, the others only in the backward one.
  const double xs[] = {-1e9, 0.0, 3.0, 6.0, 9.0, 10.0, 11.0, 13.0, 16.0, 20.0, 30.0, 50.0, 70.0, 1e9};
  const double rs[] = {0.0, 0.6, 1.5, 4.0, 1e9};
  const auto band = [&](double x, double r) { return std::pair{band_of(x, xs), band_of(r, rs)}; };
  const auto area = [&](std::size_t f) { return std::hypot(mesh.sx[f], mesh.sy[f], mesh.sz[f]); };
  long aligned[13][4] = {}, faces[13][4] = {};
  for (index_t f = 0; f < mesh.n_interior_faces; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    if (!(std::abs(mesh.sx[i]) > 0.7 * area(i))) continue;
    const std::size_t p = static_cast<std::size_t>(mesh.owner[i]), n = static_cast<std::size_t>(mesh.neighbour[i]);
    const std::size_t first = std::min(p, n), second = std::max(p, n);
    const auto [xb, rb] = band(0.5 * (mesh.cx[p] + mesh.cx[n]), std::hypot(0.5 * (mesh.cy[p] + mesh.cy[n]), 0.5 * (mesh.cz[p] + mesh.cz[n])));
    ++faces[xb][rb];
    if (mesh.cx[first] < mesh.cx[second]) ++aligned[xb][rb];
  }
  std::printf("  streamwise faces whose upstream cell comes first (%%, faces), x band by radius r:\n");
  for (int xb = 0; xb < 13; ++xb) {
    std::printf("  [%6.0f, %6.0f)", xs[xb], xs[xb + 1]);
    for (int rb = 0; rb < 4; ++rb)
      std::printf(" | %5.1f %8ld", faces[xb][rb] ? 100.0 * double(aligned[xb][rb]) / double(faces[xb][rb]) : 0.0, faces[xb][rb]);
    std::printf("\n");
  }
  // Cell aspect: lateral over frontal face area (Σ|S|(1 − |n_x|) / Σ|S_x|), ≈ Δx/Δr for a
  // wake cell, mean per band: how much more the cell couples across the stream than along it.
  std::vector<double> lateral(static_cast<std::size_t>(mesh.n_cells), 0.0), frontal(lateral);
  for (index_t f = 0; f < mesh.n_faces; ++f) {
    const std::size_t i = static_cast<std::size_t>(f);
    const double ax = std::abs(mesh.sx[i]), lat = area(i) - ax;
    for (const index_t c : {mesh.owner[i], f < mesh.n_interior_faces ? mesh.neighbour[i] : index_t(-1)}) {
      if (c < 0) continue;
      lateral[static_cast<std::size_t>(c)] += lat;
      frontal[static_cast<std::size_t>(c)] += ax;
    }
  }
  double aspect[13][4] = {};
  long cells[13][4] = {};
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    const auto [xb, rb] = band(mesh.cx[i], std::hypot(mesh.cy[i], mesh.cz[i]));
    aspect[xb][rb] += lateral[i] / std::max(frontal[i], 1e-300);
    ++cells[xb][rb];
  }
  std::printf("  mean lateral / frontal face area of the cells (cells), x band by radius r:\n");
  for (int xb = 0; xb < 13; ++xb) {
    std::printf("  [%6.0f, %6.0f)", xs[xb], xs[xb + 1]);
    for (int rb = 0; rb < 4; ++rb)
      std::printf(" | %7.1f %8ld", cells[xb][rb] ? aspect[xb][rb] / double(cells[xb][rb]) : 0.0, cells[xb][rb]);
    std::printf("\n");
  }
  // Is the strong coupling one direction (a line) or two (a plane)? The third largest
  // interior face area over the largest: ~1 for a cell as wide as it is thick (radial and
  // azimuthal faces alike), small for a cell strong across one pair of faces only.
  double second_pair[13][4] = {};
  long in_lines[13][4] = {};
  std::vector<char> lined(static_cast<std::size_t>(mesh.n_cells), 0);
  if (line_aspect > 0.0) {
    const implicit::CellLines lines = implicit::find_cell_lines(mesh, line_aspect);
    for (index_t l = 0; l < lines.n_lines(); ++l)
      if (lines.offsets[l + 1] - lines.offsets[l] > 1)
        for (index_t p = lines.offsets[l]; p < lines.offsets[l + 1]; ++p) lined[static_cast<std::size_t>(lines.cells[p])] = 1;
  }
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    std::vector<double> a;
    for (index_t e = mesh.cell_face_offsets[i]; e < mesh.cell_face_offsets[i + 1]; ++e) {
      const index_t entry = mesh.cell_faces[static_cast<std::size_t>(e)];
      const index_t f = entry >= 0 ? entry : ~entry;
      if (f < mesh.n_interior_faces) a.push_back(area(static_cast<std::size_t>(f)));
    }
    std::sort(a.begin(), a.end(), std::greater<>());
    const auto [xb, rb] = band(mesh.cx[i], std::hypot(mesh.cy[i], mesh.cz[i]));
    second_pair[xb][rb] += a.size() >= 3 ? a[2] / a[0] : 0.0;
    in_lines[xb][rb] += lined[i];
  }
  std::printf("  mean third largest / largest interior face area (%% of cells in lines%s), x band by radius r:\n",
              line_aspect > 0.0 ? "" : ": no --lines");
  for (int xb = 0; xb < 13; ++xb) {
    std::printf("  [%6.0f, %6.0f)", xs[xb], xs[xb + 1]);
    for (int rb = 0; rb < 4; ++rb)
      std::printf(" | %5.3f %5.1f", cells[xb][rb] ? second_pair[xb][rb] / double(cells[xb][rb]) : 0.0,
                  cells[xb][rb] ? 100.0 * double(in_lines[xb][rb]) / double(cells[xb][rb]) : 0.0);
    std::printf("\n");
  }
}

// Is the finite-difference Jacobian-vector product of the frozen-limiter residual linear
// and independent of its step at this state? (Newton-Krylov's GMRES assumes it is.) For
// two directions, z1 = r(u) and z2 = P^-1 r(u) (one LU-SGS solve at CFL 1e4), the product
// (r(u + e z) - r(u))/e with e = E (1 + rms u)/rms z as the solver takes it, for steps E
// from 1e-4 to 1e-10, against E = 1e-7; and J(z1 + z2) - J z1 - J z2. Norms over the far
// wake core (x > 16 D, r < 0.6 D) and the rest apart.
void print_jacobian_check(const solver::FvMesh& mesh, solver::Residual& residual, const State& u,
                          const solver::FreeStream& fs, const solver::LoadReference& ref, const LuSgsSettings& lusgs_settings) {
  const RigidFrame frame = RigidFrame::attitude(0, 0, ref.cg_body);
  const std::size_t n = static_cast<std::size_t>(mesh.n_cells);
  State r0(mesh.n_cells), scratch(mesh.n_cells);
  solver::LimiterFreeze frozen(residual);
  frozen.freeze();
  frozen.evaluate(u, frame, r0);  // records the limiter
  frozen.evaluate(u, frame, r0);
  LuSgs lusgs(mesh, fs.gas, lusgs_settings);
  lusgs.linearise(u, frame);
  std::vector<double> inv_dtau(n);
  for (std::size_t c = 0; c < n; ++c) inv_dtau[c] = lusgs.wave_sum()[c] / (2.0 * 1e4 * mesh.volume[c]);
  State z2(mesh.n_cells);
  lusgs.solve(r0, inv_dtau, 0.0, z2);
  std::vector<unsigned char> far(n);  // 1: far-wake core (an index below)
  for (std::size_t c = 0; c < n; ++c) far[c] = mesh.cx[c] > 16.0 && std::hypot(mesh.cy[c], mesh.cz[c]) < 0.6;
  const auto rms = [&](const State& a) { return std::sqrt(dot(a, a) / (5.0 * double(n))); };
  const double u_rms = rms(u);
  const auto product = [&](const State& z, double step, State& jz) {
    const double eps = step * (1.0 + u_rms) / rms(z);
    State ue = u;
    auto uv = ue.vars();
    const auto zv = z.vars();
    for (std::size_t k = 0; k < 5; ++k)
      for (std::size_t c = 0; c < n; ++c) (*uv[k])[c] += eps * (*zv[k])[c];
    frozen.evaluate(ue, frame, jz);
    auto jv = jz.vars();
    const auto rv = r0.vars();
    for (std::size_t k = 0; k < 5; ++k)
      for (std::size_t c = 0; c < n; ++c) (*jv[k])[c] = ((*jv[k])[c] - (*rv[k])[c]) / eps;
  };
  // ||a - b|| / ||b|| over the far wake core and over the rest.
  const auto difference = [&](const State& a, const State& b) {
    double d[2] = {0, 0}, m[2] = {0, 0};
    const auto av = a.vars(), bv = b.vars();
    for (std::size_t k = 0; k < 5; ++k)
      for (std::size_t c = 0; c < n; ++c) {
        const double x = (*av[k])[c] - (*bv[k])[c], y = (*bv[k])[c];
        d[far[c]] += x * x, m[far[c]] += y * y;
      }
    return std::pair{std::sqrt(d[1] / std::max(m[1], 1e-300)), std::sqrt(d[0] / std::max(m[0], 1e-300))};
  };
  std::printf("  Jacobian-vector product check (frozen limiter; relative differences: far wake core x > 16 D, r < 0.6 D | rest):\n");
  State j_ref1(mesh.n_cells), j_ref2(mesh.n_cells), jz(mesh.n_cells);
  product(r0, 1e-7, j_ref1);
  product(z2, 1e-7, j_ref2);
  for (const double step : {1e-4, 1e-5, 1e-6, 1e-8, 1e-9, 1e-10}) {
    product(r0, step, jz);
    const auto [f1, o1] = difference(jz, j_ref1);
    product(z2, step, jz);
    const auto [f2, o2] = difference(jz, j_ref2);
    std::printf("    step %.0e against 1e-7:  z = r  %.2e | %.2e    z = P^-1 r  %.2e | %.2e\n", step, f1, o1, f2, o2);
  }
  State sum = r0;
  {
    auto sv = sum.vars();
    const auto zv = z2.vars();
    const double a = rms(r0) / rms(z2);  // the two directions at the same size
    for (std::size_t k = 0; k < 5; ++k)
      for (std::size_t c = 0; c < n; ++c) (*sv[k])[c] += a * (*zv[k])[c];
    product(sum, 1e-7, jz);
    State lin = j_ref1;
    auto lv = lin.vars();
    const auto j2 = j_ref2.vars();
    for (std::size_t k = 0; k < 5; ++k)
      for (std::size_t c = 0; c < n; ++c) (*lv[k])[c] += a * (*j2[k])[c];
    const auto [f, o] = difference(jz, lin);
    std::printf("    linearity at 1e-7: |J(z1 + a z2) - J z1 - a J z2| / |J z1 + a J z2|  %.2e | %.2e\n", f, o);
  }
}

// Where the density residual of a steady state is: its share of Σ r² by x band and radius,
// and in the wake core the share and the lowest Mach number and u by x band (to see whether
// a subsonic core reaches the outlet).
void print_residual_map(const solver::FvMesh& mesh, solver::Residual& residual, const State& steady,
                        const solver::FreeStream& fs, const solver::LoadReference& ref) {
  State d(mesh.n_cells);
  residual.evaluate(steady, RigidFrame::attitude(0, 0, ref.cg_body), d);
  const double xs[] = {-1e9, 0.0, 3.0, 6.0, 9.0, 10.0, 11.0, 13.0, 16.0, 1e9};
  const double rs[] = {0.0, 0.6, 1.5, 4.0, 1e9};
  double share[9][4] = {}, total = 0;
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    const double x = mesh.cx[i], r = std::hypot(mesh.cy[i], mesh.cz[i]), q = d.rho[i] * d.rho[i];
    share[band_of(x, xs)][band_of(r, rs)] += q, total += q;
  }
  std::printf("  share of the squared density residual (%%), x band (D from the nose) by radius r:\n"
              "      x band     | r<0.6 | 0.6-1.5 | 1.5-4 | >4\n");
  for (int a = 0; a < 9; ++a)
    std::printf("  [%6.0f,%6.0f) | %5.1f | %7.1f | %5.1f | %4.1f\n", xs[a] < -1e8 ? -99.0 : xs[a], xs[a + 1] > 1e8 ? 99.0 : xs[a + 1],
                100 * share[a][0] / total, 100 * share[a][1] / total, 100 * share[a][2] / total, 100 * share[a][3] / total);
  // The wake core (r < 0.6 D) from the base to the outlet: residual share and the lowest
  // Mach number of each x band, to see whether a subsonic core reaches the outlet.
  const double wx[] = {10.0, 10.5, 11.0, 12.0, 13.0, 14.0, 16.0, 20.0, 30.0, 50.0, 70.0, 1e9};
  constexpr int nw = static_cast<int>(std::size(wx)) - 1;
  double wshare[nw] = {}, wmach[nw], wu[nw];
  for (int a = 0; a < nw; ++a) wmach[a] = 1e9, wu[a] = 1e9;
  for (index_t c = 0; c < mesh.n_cells; ++c) {
    const std::size_t i = static_cast<std::size_t>(c);
    const double x = mesh.cx[i], r = std::hypot(mesh.cy[i], mesh.cz[i]);
    if (r >= 0.6 || x < wx[0]) continue;
    const int a = band_of(x, wx);
    const solver::Primitive q = steady.primitive(c, fs.gas);
    const double speed = std::sqrt(q.u * q.u + q.v * q.v + q.w * q.w);
    wshare[a] += d.rho[i] * d.rho[i];
    wmach[a] = std::min(wmach[a], speed / fs.gas.sound_speed(q.rho, q.p));
    wu[a] = std::min(wu[a], q.u);
  }
  std::printf("  wake core r < 0.6 D: x band | residual share %% | lowest Mach | lowest u/U∞\n");
  for (int a = 0; a < nw; ++a) {
    if (wmach[a] == 1e9) continue;  // no cell in the band (a shorter domain)
    std::printf("  [%5.1f,%5.1f) | %5.1f | %6.3f | %7.3f\n", wx[a], wx[a + 1] > 1e8 ? 99.0 : wx[a + 1], 100 * wshare[a] / total,
                wmach[a], wu[a] / fs.velocity_inertial().norm());
  }
}

// The explicit local-time-stepping steady start (at most o.explicit_steady steps, to the
// implicit solve's criteria), for comparison with the implicit one: the solver stage's own
// steady solve (solver::solve_steady, the run loop of `dynstab solve`) with steady_method
// "explicit", writing its files into a temporary folder. Its loads window spans
// loads_window steps (loads_window + 1 load sets, the solve stage's convention).
void explicit_steady_start(const Options& o, const mesh::UnstructuredMesh& um, const solver::FvMesh& mesh,
                           const solver::FreeStream& fs, const solver::LoadReference& ref) {
  solver::SteadyInputs in;
  in.mesh = &um;
  in.fv = &mesh;
  in.flow.mach = fs.mach;
  in.flow.gamma = fs.gas.gamma;
  in.solver.steady_method = solver::SteadyMethod::explicit_time;
  in.solver.time_integrator = o.scheme;
  in.solver.cfl = o.cfl;
  in.solver.local_time_stepping = true;
  in.solver.max_steps = o.explicit_steady;
  in.solver.residual_drop = o.steady.residual_drop;
  in.solver.load_tolerance = o.steady.loads_tolerance;
  in.solver.load_window = o.steady.loads_window;
  in.solver.print_interval = o.verbose ? 500 : 1000000000;
  in.solver.output_interval = 1000000000;
  in.cg_body = ref.cg_body;
  in.out_dir = std::filesystem::temp_directory_path() / ("bench_implicit_explicit_steady_" + std::to_string(::getpid()));
  std::filesystem::create_directories(in.out_dir);
  const auto t1 = Clock::now();
  const double c1 = cpu_seconds();
  const solver::SteadyReport r = solver::solve_steady(in, o.verbose ? stdout : nullptr);
  std::printf("steady (explicit %s LTS, CFL %.2f): %ld steps, %.1f s (CPU %.1f s)%s; CA %.5f\n",
              std::string(solver::time_scheme_name(o.scheme)).c_str(), o.cfl, r.steps, since(t1), cpu_seconds() - c1,
              r.converged ? "" : " (NOT converged)", r.total[0]);
  std::fflush(stdout);
  std::error_code ec;
  std::filesystem::remove_all(in.out_dir, ec);
}

// The command line (see the header); exits with status 2 on a bad option.
Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_implicit: %s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    const std::string a = argv[i];
    if (a == "--level") o.level = std::atoi(next());
    else if (a == "--downstream-length") o.downstream_length = std::atof(next());
    else if (a == "--wake-max-spacing") o.wake_max_spacing = std::atof(next());
    else if (a == "--mach") o.mach = std::atof(next());
    else if (a == "--k") o.k = std::atof(next());
    else if (a == "--amplitude-deg") o.amplitude_deg = std::atof(next());
    else if (a == "--periods") o.periods = std::atof(next());
    else if (a == "--p-star") o.p_star = std::atof(next());
    else if (a == "--roll-deg") o.roll_deg = std::atof(next());
    else if (a == "--cg") o.cg = std::atof(next());
    else if (a == "--cfl") o.cfl = std::atof(next());
    else if (a == "--explicit-max-steps") o.explicit_max_steps = std::atol(next());
    else if (a == "--spp") o.spp = parse_list(next());
    else if (a == "--steps-per-deg") o.steps_per_deg = parse_list(next());
    else if (a == "--instances") {
      o.instances.clear();
      for (double v : parse_list(next())) o.instances.push_back(static_cast<int>(v));
    }
    else if (a == "--only") o.only = next();
    else if (a == "--threads") o.threads = std::atoi(next());
    else if (a == "--verbose") o.verbose = true;
    else if (a == "--sweeps") o.steady.pseudo.lusgs.sweeps = o.dual.lusgs.sweeps = std::atoi(next());
    else if (a == "--beta") o.steady.pseudo.lusgs.dissipation = o.dual.lusgs.dissipation = std::atof(next());
    else if (a == "--operator") {  // the LU-SGS operator: rusanov | central_upwind (the default)
      const std::string op = next();
      if (op != "rusanov" && op != "central_upwind") throw InputError("--operator: rusanov or central_upwind, got " + op);
      o.steady.pseudo.lusgs.op = o.dual.lusgs.op = op == "rusanov" ? LuSgsOperator::rusanov : LuSgsOperator::central_upwind;
    }
    else if (a == "--block") o.steady.pseudo.lusgs.block_cells = o.dual.lusgs.block_cells = std::atoi(next());
    else if (a == "--lines") o.steady.pseudo.lusgs.line_aspect = o.dual.lusgs.line_aspect = std::atof(next());
    else if (a == "--cfl-max") o.steady.pseudo.cfl_max = std::atof(next());
    else if (a == "--residual-drop") o.steady.residual_drop = std::atof(next());
    else if (a == "--max-iterations") o.steady.max_iterations = std::atoi(next());
    else if (a == "--inner-drop" || a == "--inner-cfl" || a == "--inner-loads" || a == "--extra-inner") {
      std::fprintf(stderr,
                   "bench_implicit: %s is no longer supported: the dual-time runs are the library's motion runs "
                   "(motion::run_motion), whose settings fix only the inner iterations' limit (--max-inner) and "
                   "LU-SGS smoother\n",
                   a.c_str());
      std::exit(2);
    }
    else if (a == "--max-inner") o.dual.max_inner = std::atoi(next());
    else if (a == "--loads-tolerance") o.steady.loads_tolerance = std::atof(next());
    else if (a == "--extra-loads") o.extra_loads = parse_list(next());
    else if (a == "--explicit-steady") o.explicit_steady = std::atoi(next());
    else if (a == "--freeze-limiter") o.steady.freeze_limiter_drop = std::atof(next());
    else if (a == "--freeze-at-iteration") o.freeze_at_iteration = std::atoi(next());
    else if (a == "--newton-krylov") o.steady.newton_krylov.vectors = std::atoi(next());
    else if (a == "--explicit-from-time-spectral") o.explicit_from_time_spectral = std::atoi(next());
    else if (a == "--campaign") o.campaign = next();
    else if (a == "--checkpoint-minutes") o.checkpoint_minutes = std::atof(next());
    else if (a == "--newton-krylov-after") o.steady.newton_krylov_after = std::atoi(next());
    else if (a == "--newton-krylov-drop") o.steady.newton_krylov_drop = std::atof(next());
    else if (a == "--krylov-forcing") o.steady.newton_krylov.forcing = std::atof(next());
    else if (a == "--krylov-perturbation") o.steady.newton_krylov.perturbation = std::atof(next());
    else if (a == "--residual-map") o.residual_map = true;
    else if (a == "--jacobian-check") o.jacobian_check = true;
    else if (a == "--sweep-alignment") o.sweep_alignment = true;
    else if (a == "--watch-own-loads") o.watch_own_loads = true;
    else if (a == "--limiter") {
      const std::string s = next();
      bool found = false;
      for (int l = 0; l < static_cast<int>(std::size(solver::limiter_names)); ++l)
        if (solver::limiter_names[l] == s) o.scheme_space.limiter = static_cast<solver::Limiter>(l), found = true;
      if (!found) {
        std::fprintf(stderr, "bench_implicit: unknown limiter %s\n", s.c_str());
        std::exit(2);
      }
    }
    else if (a == "--scheme") {
      const std::string s = next();
      o.scheme = s == "ssp_rk3" ? solver::TimeScheme::ssp_rk3 : s == "ssp_rk2" ? solver::TimeScheme::ssp_rk2
                                                                              : solver::TimeScheme::euler;
    } else {
      std::fprintf(stderr, "bench_implicit: unknown option %s (see the header of bench/implicit_bench.cpp)\n", a.c_str());
      std::exit(2);
    }
  }
  return o;
}

// A campaign's files belong to this very command line (less what does not change results).
std::string campaign_tag_of(int argc, char** argv) {
  std::string tag = "bench_implicit";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" || a == "--checkpoint-minutes") ++i;
    else if (a != "--verbose") tag += " " + a;
  }
  return tag;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  solver::set_threads(o.threads);
  const std::string campaign_tag = campaign_tag_of(argc, argv);
  if (!o.campaign.empty()) std::filesystem::create_directories(o.campaign);
  const auto campaign_file = [&](const std::string& name) { return o.campaign.empty() ? std::string() : o.campaign + "/" + name; };

  // 1. Mesh and steady start.
  auto t0 = Clock::now();
  geometry::GeometryConfig geo;
  geo.cg_x = o.cg;
  mesher::MeshConfig mc;
  mc.level = o.level;
  if (o.downstream_length > 0.0) mc.downstream_length = o.downstream_length;
  if (o.wake_max_spacing >= 0.0) mc.wake_max_spacing = o.wake_max_spacing;
  const mesh::UnstructuredMesh um = mesher::build_mesh(geo, mc).mesh;
  const solver::FvMesh mesh = solver::build_fv_mesh(um);
  const double mesh_s = since(t0);
  const solver::FreeStream fs{o.mach, solver::Gas{1.4}};
  solver::LoadReference ref;
  ref.cg_body = Eigen::Vector3d(o.cg, 0, 0);
  solver::Residual residual(mesh, fs, o.scheme_space);
  std::printf("Basic Finner level %d: %d cells, mesh %.1f s; M %.2f, CG %.2f D, %d threads, explicit %s at CFL %.2f\n",
              o.level, mesh.n_cells, mesh_s, o.mach, o.cg, solver::max_threads(),
              std::string(solver::time_scheme_name(o.scheme)).c_str(), o.cfl);
  if (const double aspect = o.steady.pseudo.lusgs.line_aspect; aspect > 0.0) {
    const auto tl = Clock::now();
    const implicit::CellLines lines = implicit::find_cell_lines(mesh, aspect);
    std::printf("line-implicit LU-SGS (aspect >= %g): %d lines, %d cells in lines of 2 or more, longest %d, found in %.2f s\n",
                aspect, lines.n_lines(), lines.cells_in_lines(), lines.longest, since(tl));
  }
  if (o.sweep_alignment) {
    print_sweep_alignment(mesh, o.steady.pseudo.lusgs.line_aspect);
    return 0;
  }
  State steady = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  const SteadySettings& ss = o.steady;
  t0 = Clock::now();
  const double c0 = cpu_seconds();
  solver::LimiterFreeze limiter(residual);  // --freeze-at-iteration freezes it
  const auto progress = [&](const SteadyIteration& it) {
    if (it.iteration == o.freeze_at_iteration) limiter.freeze();  // from the next evaluation on
    if (o.verbose && (it.iteration % 25 == 0 || it.krylov.iterations > 0))
      std::printf("    %5d cfl %8.3g drop %9.3e dC %9.3e CA %.8f Cl %.8f%s\n", it.iteration, it.cfl, it.residual_drop,
                  it.loads_change, it.coefficients[0], it.coefficients[3],
                  it.krylov.iterations > 0 ? (" gmres " + std::to_string(it.krylov.iterations) + " " +
                                              std::to_string(it.krylov.relative_residual)).c_str() : "");
  };
  SteadyResult sr;
  std::vector<double> steady_saved;  // first residual, iterations
  if (!o.campaign.empty() && load_state(campaign_file("steady.state"), campaign_tag, steady, steady_saved) &&
      steady_saved.size() == 2) {
    sr.first_residual = steady_saved[0];
    sr.iterations = static_cast<int>(steady_saved[1]);
    sr.loads = solver::integrate_loads(mesh, steady, fs, ref);
    std::printf("steady: loaded from %s (%d iterations); CA %.8f\n", campaign_file("steady.state").c_str(), sr.iterations,
                sr.loads.total.coefficients[0]);
  } else {
    sr = solve_steady(limiter, steady, RigidFrame::attitude(0, 0, ref.cg_body), ref, ss, progress);
    if (!o.campaign.empty())
      save_state(campaign_file("steady.state"), campaign_tag, steady, {sr.first_residual, double(sr.iterations)});
  }
  const auto& tm = sr.timings;
  if (tm.iterations > 0) {  // solved in this run
    std::printf("  per iteration: residual %.1f ms, linearise %.1f ms, LU-SGS (Newton-Krylov: GMRES) %.1f ms, update %.1f ms\n",
                1e3 * tm.rhs / tm.iterations, 1e3 * tm.linearise / tm.iterations, 1e3 * tm.solve / tm.iterations,
                1e3 * tm.update / tm.iterations);
    std::printf("steady (implicit LU-SGS): %d iterations, %.1f s (CPU %.1f s), density residual drop %.2e, loads change %.2e%s; CA %.8f\n",
                sr.iterations, since(t0), cpu_seconds() - c0, sr.residual_drop, sr.loads_change,
                sr.converged ? "" : " (NOT converged)", sr.loads.total.coefficients[0]);
  }
  if (o.residual_map) print_residual_map(mesh, residual, steady, fs, ref);
  if (o.jacobian_check) print_jacobian_check(mesh, residual, steady, fs, ref, o.steady.pseudo.lusgs);
  if (o.freeze_at_iteration > 0) limiter.release();
  if (sr.newton_krylov_from > 0)
    std::printf("  Newton-Krylov from iteration %d: %ld Jacobian products (%.1f per iteration)\n", sr.newton_krylov_from,
                sr.krylov_iterations, double(sr.krylov_iterations) / std::max(1, sr.iterations - sr.newton_krylov_from + 1));
  if (sr.limiter_frozen_at > 0) {
    State d(mesh.n_cells);
    residual.evaluate(steady, RigidFrame::attitude(0, 0, ref.cg_body), d);  // the live limiter again
    std::printf("  limiter frozen after iteration %d; live-limiter density residual of the result %.2e (drop %.2e)\n",
                sr.limiter_frozen_at, solver::residual_norms(d)[0], solver::residual_norms(d)[0] / sr.first_residual);
  }
  std::fflush(stdout);
  if (o.explicit_steady > 0) explicit_steady_start(o, um, mesh, fs, ref);
  if (o.only == "steady") return 0;

  std::vector<Row> rows;
  // The explicit run of motion m in n_steps steps (motion::run_motion), from `start` (the
  // steady state by default), sampling `coefficient` every `sample_every` steps from step 0;
  // false when --explicit-max-steps ends it early (its times extrapolated).
  auto explicit_run = [&](const motion::Motion& m, long n_steps, long sample_every, int coefficient,
                          std::vector<double>& samples, Row& row, const State* start = nullptr) {
    motion::RunSettings rs;
    rs.method = implicit::Method::explicit_time;
    rs.time_scheme = o.scheme;
    rs.time_step = m.duration() / static_cast<double>(n_steps);  // the library takes round(duration / Δt) steps of it
    rs.frames = 0;
    rs.max_steps = o.explicit_max_steps;
    const long run = o.explicit_max_steps > 0 ? std::min(o.explicit_max_steps, n_steps) : n_steps;
    // A campaign keeps the run in DIR: the library's checkpoint and load history (the samples
    // of every invocation) and, once it has finished, its times {wall s, CPU s}, which the same
    // command then only prints.
    char name[96];
    std::snprintf(name, sizeof name, "explicit_c%d_dt%.9e_%ld", coefficient, rs.time_step, n_steps);
    const std::string files = campaign_file(name);
    motion::RunOutputs out;
    if (!files.empty()) {
      out.forces_csv = files + "_forces.csv";
      out.checkpoint = files + ".checkpoint";
      out.checkpoint_tag = campaign_tag;
      rs.checkpoint_interval_s = 60.0 * o.checkpoint_minutes;
    }
    const auto samples_of_history = [&] {
      const io::LoadHistory history = io::read_load_history(out.forces_csv);
      const std::vector<double>& steps = history.column("step");
      const std::vector<double>& values = history.column(loads::coefficient_names[static_cast<std::size_t>(coefficient)]);
      samples.clear();
      for (std::size_t i = 0; i < steps.size(); ++i)
        if (std::lround(steps[i]) % sample_every == 0) samples.push_back(values[i]);
    };
    State no_state;  // a finished run's file holds its times alone
    std::vector<double> finished;
    double wall = 0.0, cpu = 0.0;
    if (!files.empty() && load_state(files + ".done", campaign_tag, no_state, finished) && finished.size() == 2 &&
        std::filesystem::exists(out.forces_csv)) {
      wall = finished[0], cpu = finished[1];
      samples_of_history();
      std::printf("    explicit run finished in an earlier invocation: %s\n", out.forces_csv.c_str());
    } else {
      State u = start ? *start : steady;
      long resumed_from = 0, last_step = 0;
      bool first_record = true;
      const auto t1 = Clock::now();
      const double c1 = cpu_seconds();
      const auto on_step = [&](const motion::StepRecord& r) {
        if (first_record && r.step > 0) {  // a fresh run records step 0 first, a resumed one the step after its checkpoint
          resumed_from = r.step - 1;
          std::printf("    explicit run resumed from %s at step %ld of %ld\n", out.checkpoint.c_str(), resumed_from, run);
          std::fflush(stdout);
        }
        first_record = false;
        last_step = r.step;
        const double value = r.loads->total.coefficients[static_cast<std::size_t>(coefficient)];
        if (r.step % sample_every == 0) samples.push_back(value);
        if (o.verbose && r.step > 0 && r.step % (r.step <= 1000 ? 100 : 1000) == 0)  // a long run's progress
          std::printf("    explicit step %ld of %ld, t %.4f, coefficient %.8f, %.0f CPU s, %.1f h left\n", r.step, run,
                      r.time, value, cpu_seconds() - c1,
                      since(t1) / double(r.step - resumed_from) * double(run - r.step) / 3600.0);  // at this invocation's pace
      };
      motion::RunStats stats;
      try {
        stats = motion::run_motion(m, residual, u, ref, rs, out, on_step);
      } catch (const solver::BadStateError& e) {  // where and when, for the log
        index_t c = 0;
        while (c < mesh.n_cells && mesh.cell_from_mesh[static_cast<std::size_t>(c)] != e.cell) ++c;
        const std::size_t i = static_cast<std::size_t>(std::min(c, mesh.n_cells - 1));
        std::printf("  explicit run failed at step %ld of %ld (t %.5f): %s; cell at x %.4f, r %.4f D\n", last_step + 1, run,
                    double(last_step + 1) * rs.time_step, e.what(), mesh.cx[i], std::hypot(mesh.cy[i], mesh.cz[i]));
        throw;
      }
      if (!stats.resume_note.empty()) std::printf("    %s\n", stats.resume_note.c_str());
      // The library's checkpoint keeps the wall time of the invocations before, not their CPU
      // time: a resumed run's CPU time is this invocation's per step.
      const long stepped = std::max(1L, stats.steps - resumed_from);
      wall = stats.wall_s;
      cpu = (cpu_seconds() - c1) * double(stats.steps) / double(stepped);
      if (resumed_from > 0)
        std::printf("    explicit run: %ld steps in this invocation, %.3f CPU s per step\n", stepped,
                    (cpu_seconds() - c1) / double(stepped));
      if (!files.empty()) {
        samples_of_history();  // the steps of the invocations before too
        save_state(files + ".done", campaign_tag, no_state, {wall, cpu});
      }
    }
    row.seconds = wall * double(n_steps) / double(run);
    row.cpu = cpu * double(n_steps) / double(run);
    row.extrapolated = run < n_steps;
    row.cost = std::to_string(n_steps) + " steps";
    return run == n_steps;
  };
  // A dual-time run of motion m from the steady state (motion::run_motion, the inner
  // iterations as o.dual sets them): `coefficient` at every step from step 0.
  auto dual_time_run = [&](const motion::Motion& m, motion::RunSettings rs, int coefficient, Row& row) {
    rs.method = implicit::Method::dual_time;
    rs.frames = 0;
    State u = steady;
    std::vector<double> samples;
    const double c1 = cpu_seconds();
    const motion::RunStats stats = motion::run_motion(m, residual, u, ref, rs, {}, [&](const motion::StepRecord& r) {
      samples.push_back(r.loads->total.coefficients[static_cast<std::size_t>(coefficient)]);
      if (o.verbose && r.step > 0)
        std::printf("    step %ld: %d inner, %s %.8f\n", r.step, r.inner_iterations,
                    std::string(loads::coefficient_names[static_cast<std::size_t>(coefficient)]).c_str(), samples.back());
    });
    row.seconds = stats.wall_s;
    row.cpu = cpu_seconds() - c1;
    row.cost = std::to_string(stats.steps) + " steps, " + std::to_string(stats.inner_iterations) + " inner";
    return samples;
  };
  // The inner criteria of the library's dual-time runs (its DualTimeSettings).
  const std::string inner_label = [] {
    const DualTimeSettings d;
    char b[64];
    std::snprintf(b, sizeof b, ", inner %.0e/%.0e", d.inner_drop, d.loads_tolerance);
    return std::string(b);
  }();
  std::vector<SteadySettings> steadies{o.steady};
  for (double tol : o.extra_loads) {
    steadies.push_back(o.steady);
    steadies.back().loads_tolerance = tol;
  }
  auto loads_label = [](const SteadySettings& st) {
    char b[64];
    std::snprintf(b, sizeof b, ", loads %.0e", st.loads_tolerance);
    return std::string(b);
  };

  // 2. Harmonic pitch: α = αA sin ωt, ω = 2kM (Eq. 3.1–3.2).
  if (o.only.empty() || o.only == "pitch") {
    const double amp = o.amplitude_deg * deg;
    const int n_periods = static_cast<int>(std::lround(o.periods));
    const auto pitch_over = [&](int periods) {
      return motion::Motion("harmonic_pitch",
                            kinematics::harmonic_pitch(0.0, amp, o.k, periods, kinematics::speed_of_mach(o.mach)));
    };
    const motion::Motion pitch = pitch_over(n_periods);
    const double period = kinematics::period_of(pitch.pitch().omega);
    const auto pitch_frame = [&](double t) { return motion::rigid_frame(pitch.at(t), ref.cg_body); };
    std::printf("harmonic pitch: k %.3f, amplitude %.2f deg, period %.3f D/c, %d periods\n", o.k, o.amplitude_deg,
                period, n_periods);
    auto derive = [&](const std::vector<double>& cm, int spp, Row& row) {
      const auto d = pitch_derivatives(kinematics::first_harmonic(last_period(cm, spp)), amp, o.k);
      row.value = d.cm_q_plus_cm_alpha_dot, row.value2 = d.cm_alpha;
    };
    // The explicit run over `periods` from `start` (the steady state by default).
    const std::size_t pitch_first = rows.size();  // the explicit row goes first: the table's reference
    auto explicit_pitch = [&](int periods, const State* start, const std::string& label) {
      Row row{"explicit " + std::string(solver::time_scheme_name(o.scheme)) + label, "", 0, 0, false, NAN, NAN, ""};
      State dudt(mesh.n_cells);
      residual.evaluate(steady, pitch_frame(0.0), dudt);  // t = 0: largest pitch rate
      const double dt_cfl = residual.time_step(o.cfl);
      const int spp = 100;  // samples per period
      const long per_sample = static_cast<long>(std::ceil(period / spp / dt_cfl));
      const motion::Motion m = pitch_over(periods);
      const long n_steps = per_sample * spp * periods;
      row.setting = "CFL " + std::to_string(o.cfl).substr(0, 4) + ", dt " + std::to_string(m.duration() / double(n_steps));
      std::vector<double> cm;
      if (explicit_run(m, n_steps, per_sample, 4, cm, row, start)) derive(cm, spp, row);
      rows.insert(rows.begin() + static_cast<std::ptrdiff_t>(pitch_first), row);
      std::printf("  explicit%s: %.1f s%s\n", label.c_str(), row.seconds, row.extrapolated ? " (extrapolated)" : "");
      std::fflush(stdout);
    };
    if (o.explicit_from_time_spectral == 0) explicit_pitch(n_periods, nullptr, "");
    State ts_start;  // instance 0 (t = 0) of the first time-spectral solution
    for (const double spp_d : o.spp) {
      const int spp = static_cast<int>(spp_d);
      Row row{"dual time BDF2", std::to_string(spp) + " steps/period" + inner_label, 0, 0, false, NAN, NAN, ""};
      motion::RunSettings rs = o.dual;
      rs.steps_per_period = spp;
      derive(dual_time_run(pitch, rs, 4, row), spp, row);
      rows.push_back(row);
      std::printf("  dual time %d: %.1f s\n", spp, row.seconds);
      std::fflush(stdout);
    }
    for (const SteadySettings& sts : steadies)
    for (const int n : o.instances) {
      Row row{"time-spectral", "N = " + std::to_string(n) + loads_label(sts), 0, 0, false, NAN, NAN, ""};
      TimeSpectralSettings ts;
      ts.instances = n;
      ts.iterations = sts;
      ts.iterations.residual_reference = sr.first_residual;
      ts.iterations.freeze_limiter_drop = 0.0;  // not for coupled instances (one residual)
      if (o.watch_own_loads) {  // the derivative's coefficients alone decide (level 2: the wake moves CA)
        ts.iterations.loads_watched = {false, false, true, false, true, false};
        ts.iterations.residual_drop = 1.0;
      }
      // A campaign keeps the first solution: instance 0 and {wall, CPU, sweeps, converged, values}.
      const std::string saved_file = ts_start.size() == 0 ? campaign_file("time_spectral_first.state") : std::string();
      State first(mesh.n_cells);
      std::vector<double> saved;
      if (!saved_file.empty() && load_state(saved_file, campaign_tag, first, saved) && saved.size() == 6) {
        ts_start = first;
        row.seconds = saved[0], row.cpu = saved[1], row.value = saved[4], row.value2 = saved[5];
        row.cost = std::to_string(long(saved[2])) + " sweeps" + (saved[3] > 0 ? "" : " (not converged)") + " (earlier invocation)";
        rows.push_back(row);
        std::printf("  time-spectral %d: loaded from %s\n", n, saved_file.c_str());
        continue;
      }
      std::vector<State> inst;
      const double c1 = cpu_seconds();
      const TimeSpectralResult r = solve_time_spectral(residual, inst, steady, period, pitch_frame, ref, ts);
      row.cpu = cpu_seconds() - c1;
      if (ts_start.size() == 0) ts_start = inst.front();
      std::vector<double> cm;
      for (const auto& c : r.coefficients) cm.push_back(c[4]);
      const auto d = pitch_derivatives(kinematics::first_harmonic(cm), amp, o.k);
      row.seconds = r.wall_s;
      row.value = d.cm_q_plus_cm_alpha_dot, row.value2 = d.cm_alpha;
      row.cost = std::to_string(r.iterations) + " sweeps" + (r.converged ? "" : " (not converged)");
      rows.push_back(row);
      if (!saved_file.empty())
        save_state(saved_file, campaign_tag, inst.front(),
                   {row.seconds, row.cpu, double(r.iterations), r.converged ? 1.0 : 0.0, row.value, row.value2});
      std::printf("  time-spectral %d: %.1f s\n", n, row.seconds);
      std::fflush(stdout);
    }
    // The explicit check of the periodic solution: the explicit scheme over
    // explicit_from_time_spectral periods started on the time-spectral instance at t = 0
    // (a periodic solution of the same equations returns to it; no start-up transient).
    if (o.explicit_from_time_spectral > 0 && ts_start.size() > 0)
      explicit_pitch(o.explicit_from_time_spectral, &ts_start, " (from time-spectral)");
  }

  // 3. Constant roll rate at α = 0: φ = pt, p = 2p*M (Eqs. 3.14–3.15), through roll_deg.
  if (o.only.empty() || o.only == "roll") {
    const motion::Motion roll("constant_roll_rate", kinematics::constant_roll_rate(0.0, 0.0, o.roll_deg * deg, o.p_star,
                                                                                   kinematics::speed_of_mach(o.mach)));
    const double duration = roll.duration();
    std::printf("constant roll rate: p* %.4f, %.0f deg in %.3f D/c\n", o.p_star, o.roll_deg, duration);
    {
      Row row{"explicit " + std::string(solver::time_scheme_name(o.scheme)), "", 0, 0, false, NAN, NAN, ""};
      State dudt(mesh.n_cells);
      residual.evaluate(steady, motion::rigid_frame(roll.at(0.0), ref.cg_body), dudt);
      const long n = static_cast<long>(std::ceil(duration / residual.time_step(o.cfl)));
      row.setting = "CFL " + std::to_string(o.cfl).substr(0, 4) + ", dt " + std::to_string(duration / n);
      std::vector<double> cl;
      if (explicit_run(roll, n, 1, 3, cl, row)) {
        row.value = cl.back() / o.p_star;
        // The roll angle after which Cl stays within 0.5 % of its final value: a shorter
        // explicit run gives the same Clp to that accuracy (docs/performance.md).
        std::size_t k = cl.size() - 1;
        while (k > 0 && std::abs(cl[k - 1] - cl.back()) <= 5e-3 * std::abs(cl.back())) --k;
        std::printf("  explicit Cl within 0.5 %% of its final value from %.2f deg (step %zu of %ld)\n",
                    o.roll_deg * double(k) / double(n), k, n);
      }
      rows.push_back(row);
      std::printf("  explicit: %.1f s%s\n", row.seconds, row.extrapolated ? " (extrapolated)" : "");
      std::fflush(stdout);
    }
    for (const double spd : o.steps_per_deg) {
      Row row{"dual time BDF2", std::to_string(spd).substr(0, 4) + " steps/deg" + inner_label, 0, 0, false, NAN, NAN, ""};
      motion::RunSettings rs = o.dual;
      rs.steps_per_degree = spd;
      row.value = dual_time_run(roll, rs, 3, row).back() / o.p_star;
      rows.push_back(row);
      std::printf("  dual time %.1f/deg: %.1f s\n", spd, row.seconds);
      std::fflush(stdout);
    }
    for (const SteadySettings& sts : steadies) {
      Row row{"rotating frame", "steady, LU-SGS" + loads_label(sts), 0, 0, false, NAN, NAN, ""};
      State u = steady;
      SteadySettings rs = sts;
      rs.residual_reference = sr.first_residual;  // the same drop as the steady start
      if (o.watch_own_loads) {  // Cl alone decides (level 2: the wake moves CA)
        rs.loads_watched = {false, false, false, true, false, false};
        rs.residual_drop = 1.0;
      }
      const double c1 = cpu_seconds();
      const SteadyResult r = solve_rotating_frame(residual, u, o.p_star, ref, rs, progress);
      row.cpu = cpu_seconds() - c1;
      row.seconds = r.wall_s;
      row.value = r.loads.total.coefficients[3] / o.p_star;
      row.cost = std::to_string(r.iterations) + " iterations" + (r.converged ? "" : " (not converged)");
      rows.push_back(row);
      std::printf("  rotating frame: %.1f s\n", row.seconds);
    }
  }

  // 4. The table: value, relative to the explicit answer of its motion, speed-up.
  std::printf("\n| method | setting | cost | wall s | CPU s | Cmq+Cmad or Clp | Cma | vs explicit | speed-up (wall) | speed-up (CPU) |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  const Row* base = nullptr;
  for (const Row& r : rows) {
    if (r.method.rfind("explicit", 0) == 0) base = &r;
    const double rel = base && std::isfinite(base->value) ? (r.value - base->value) / std::abs(base->value) : NAN;
    std::printf("| %s | %s | %s | %.1f%s | %.1f | %.4f | %.4f | %+.2f %% | %.1f | %.1f |\n", r.method.c_str(),
                r.setting.c_str(), r.cost.c_str(), r.seconds, r.extrapolated ? " (extrap.)" : "", r.cpu, r.value,
                r.value2, 100 * rel, base ? base->seconds / r.seconds : NAN, base ? base->cpu / r.cpu : NAN);
  }
  return 0;
}
