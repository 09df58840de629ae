// Shared set-ups of the steady-solver tests (limiter freezing, Newton–Krylov): the level-0
// Basic Finner at M 1.89, α 0, CG 5.5 D with its reference steady state (LU-SGS with the
// live limiter to a density drop of 1e-6 and loads steady to 1e-9), and the check that
// time-spectral refuses iteration settings its coupled instances cannot take.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "dynstab/errors.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/implicit/time_spectral.hpp"
#include "dynstab/mesher.hpp"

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

  /// The reference: live limiter, density drop 1e-6, loads steady to 1e-9 (asserted converged).
  SteadyResult live_reference() {
    solver::State u = u0;
    SteadySettings s;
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

/// Time-spectral with `iterations` as its pseudo-time settings throws InputError.
inline void expect_time_spectral_refuses(solver::Residual& residual, const solver::State& u,
                                         const solver::RigidFrame& frame, const SteadySettings& iterations) {
  TimeSpectralSettings ts;
  ts.instances = 3;
  ts.iterations = iterations;
  std::vector<solver::State> instances;
  const FrameAtTime at = [&](double) { return frame; };
  EXPECT_THROW(solve_time_spectral(residual, instances, u, 10.0, at, solver::LoadReference{}, ts), InputError);
}

}  // namespace dynstab::implicit::testing
