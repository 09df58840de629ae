// dynstab fast paths (docs/design.md §4, §8): implicit methods on the solver's residual,
// each checked against the explicit time-accurate reference (tests/implicit).
//
//   lusgs.hpp           LuSgs: matrix-free LU-SGS on a first-order Jacobian (central-upwind or Rusanov)
//                       (point or line-implicit sweeps)
//   cell_lines.hpp      find_cell_lines: lines of strongly coupled (stretched) cells
//   steady.hpp          PseudoTimeIterator, solve_steady: implicit steady solver (CFL ramp)
//   dual_time.hpp       DualTimeIntegrator: BDF2 dual time stepping for any rigid motion
//   rotating_frame.hpp  RotatingFrameResidual, solve_rotating_frame: Clp from one solve
//   time_spectral.hpp   solve_time_spectral: harmonic balance of harmonic pitch
//   method.hpp          Method: explicit | dual_time | rotating_frame | time_spectral
#pragma once

#include "dynstab/implicit/cell_lines.hpp"
#include "dynstab/implicit/dual_time.hpp"
#include "dynstab/implicit/lusgs.hpp"
#include "dynstab/implicit/method.hpp"
#include "dynstab/implicit/rotating_frame.hpp"
#include "dynstab/implicit/steady.hpp"
#include "dynstab/implicit/time_spectral.hpp"
