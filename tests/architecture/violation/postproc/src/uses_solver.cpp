// Fixture: post-processing that reaches into the solver, against the dependency rule.
#include "dynstab/solver/fv_mesh.hpp"
