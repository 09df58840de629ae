// Shared set-ups of the steady-solver tests (limiter freezing, Newton–Krylov): the level-0
// Basic Finner at M 1.89, α 0, CG 5.5 D with its reference steady state (LU-SGS with the
// live limiter to a density drop of 1e-6 and loads steady to 1e-9), the loads comparison,
// and the check that settings needing a freezable limiter are refused where there is none.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "dynstab/errors.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/implicit/time_spectral.hpp"
#include "dynstab/mesher.hpp"
#include "test_meshes.hpp"

namespace dynstab::implicit::testing {

/// Built in place (the residual refers to the mesh and the free stream): not copyable.
struct BasicFinnerLevel0 {
  solver::FvMesh mesh;
  solver::FreeStream fs{1.89, solver::Gas{1.4}};
  solver::LoadReference ref;
  solver::RigidFrame frame;
  solver::Residual residual;
  solver::State u0;  // the free stream

  BasicFinnerLevel0()
      : mesh(solver::build_fv_mesh(mesher::build_mesh(geometry::GeometryConfig{}, level0()).mesh)),
        ref(reference()),
        frame(solver::RigidFrame::attitude(0.0, 0.0, ref.cg_body)),
        residual(mesh, fs, solver::Scheme{}),
        u0(solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas)) {}
  BasicFinnerLevel0(const BasicFinnerLevel0&) = delete;
  BasicFinnerLevel0& operator=(const BasicFinnerLevel0&) = delete;

  /// The reference: live limiter, density drop 1e-6, loads steady to 1e-9 (asserted converged),
  /// by the Rusanov split's iterations (479): with the live limiter the central-upwind
  /// operator leaves the loads moving by 2e-8 in minmod's switching after 1000
  /// (docs/performance.md §8.9), which no default criterion asks for but this reference does.
  SteadyResult live_reference() {
    solver::State u = u0;
    SteadySettings s;
    s.pseudo.lusgs.op = solver::LuSgsOperator::rusanov;
    s.residual_drop = 1e-6;
    s.loads_tolerance = 1e-9;
    const SteadyResult r = solve_steady(residual, u, frame, ref, s);
    EXPECT_TRUE(r.converged);
    return r;
  }

 private:
  static mesher::MeshConfig level0() {
    mesher::MeshConfig mc;
    mc.level = 0;
    return mc;
  }
  static solver::LoadReference reference() {
    solver::LoadReference r;
    r.cg_body = Eigen::Vector3d(5.5, 0, 0);
    return r;
  }
};

/// All six total coefficients of a and b within tol.
inline void expect_same_loads(const solver::Loads& a, const solver::Loads& b, double tol) {
  for (std::size_t c = 0; c < 6; ++c) EXPECT_NEAR(a.total.coefficients[c], b.total.coefficients[c], tol) << c;
}

/// On the small finned test body: the generic steady solver without a residual to freeze,
/// and time-spectral (its instances share one residual), both throw InputError for
/// `settings`, which need a freezable limiter.
inline void expect_refused_without_a_residual_and_by_time_spectral(const SteadySettings& settings) {
  const solver::FvMesh mesh = solver::build_fv_mesh(body_mesh({}));
  const solver::FreeStream fs{1.89, solver::Gas{1.4}};
  solver::Residual residual(mesh, fs, solver::Scheme{});
  const solver::RigidFrame frame = solver::RigidFrame::attitude(0.0, 0.0, Eigen::Vector3d(1.5, 0, 0));
  const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) { residual.evaluate(v, frame, r); };
  solver::State u = solver::uniform_state(mesh.n_cells, fs.inertial(), fs.gas);
  EXPECT_THROW(solve_steady(mesh, fs, rhs, u, frame, solver::LoadReference{}, settings), InputError);
  TimeSpectralSettings ts;
  ts.instances = 3;
  ts.iterations = settings;
  std::vector<solver::State> instances;
  const FrameAtTime at = [&](double) { return frame; };
  EXPECT_THROW(solve_time_spectral(residual, instances, u, 10.0, at, solver::LoadReference{}, ts), InputError);
}

}  // namespace dynstab::implicit::testing
