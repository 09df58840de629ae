#include "dynstab/solver/parallel.hpp"

#include <omp.h>

namespace dynstab::solver {

void set_threads(int n) {
  if (n > 0) omp_set_num_threads(n);
}
int max_threads() { return omp_get_max_threads(); }

}  // namespace dynstab::solver
