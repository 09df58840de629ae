// dynstab solver stage (docs/design.md §4; paper §2.1, Eqs. 2.1–2.15, Table 2.1): 3-D
// compressible Euler, cell-centred finite volumes on an owner/neighbour face list, KNP
// central-upwind flux with TVD-limited face interpolation, on a rigidly moving mesh.
//
// The pieces, each a small header (docs/theory.md shows how they fit):
//   fv_mesh.hpp          FvMesh: faces, metrics (S_f, G_f, volumes, weights), built once
//   gas.hpp, state.hpp   ideal gas, free stream, conservative state (SoA)
//   rigid_frame.hpp      RigidFrame: R, ω_body, v_cg, r_cg as the residual sees the motion
//   flux.hpp             flux_knp / flux_kt / flux_euler (one face)
//   limiters.hpp         ψ(r): minmod, van Leer, van Albada, superbee, none
//   boundary.hpp         slip wall, characteristic far field and outlet
//   residual.hpp         Residual::evaluate(state, frame, dudt): the spatial operator
//   limiter_freeze.hpp   LimiterFreeze: the residual with its limiter values frozen (steady solves)
//   time_integrator.hpp  forward Euler, SSP-RK2, SSP-RK3 on a callable
//   loads.hpp            wall pressure loads and coefficients about the CG
//   output.hpp           solution.cgns, forces.csv
//   config.hpp           [flow], [solver]
//   run_loop.hpp         run_steps: the one loop of every iterative solve, steppers and observers
//   steady.hpp           solve_steady: the static-attitude solve of the pipeline
#pragma once

#include "dynstab/solver/boundary.hpp"
#include "dynstab/solver/config.hpp"
#include "dynstab/solver/flux.hpp"
#include "dynstab/solver/fv_mesh.hpp"
#include "dynstab/solver/gas.hpp"
#include "dynstab/solver/limiter_freeze.hpp"
#include "dynstab/solver/limiters.hpp"
#include "dynstab/solver/loads.hpp"
#include "dynstab/solver/output.hpp"
#include "dynstab/solver/parallel.hpp"
#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/rigid_frame.hpp"
#include "dynstab/solver/run_loop.hpp"
#include "dynstab/solver/state.hpp"
#include "dynstab/solver/steady.hpp"
#include "dynstab/solver/time_integrator.hpp"
