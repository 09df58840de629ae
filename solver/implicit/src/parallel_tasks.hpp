// Coarse tasks over OpenMP threads: body(t) for t in [0, n), one task at a time per thread.
// solver::parallel_for runs short loops serially (a threshold meant for per-cell loops);
// the LU-SGS blocks are few and each is long, so they need their own loop.
#pragma once

#include "dynstab/solver/parallel.hpp"

namespace dynstab::implicit {

template <class Body>
inline void parallel_tasks(solver::index_t n, Body&& body) {
#pragma omp parallel for schedule(dynamic, 1) if (n > 1)
  for (solver::index_t t = 0; t < n; ++t) body(t);
}

}  // namespace dynstab::implicit
