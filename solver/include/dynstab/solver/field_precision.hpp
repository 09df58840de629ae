// How an output's viewing arrays are stored: CGNS RealSingle or RealDouble
// (io::FieldPrecision). The steady FlowSolution and the motion runs' solution frames are
// for viewing, so single precision (7 significant digits; VTK renders in float anyway)
// halves them at no visible cost. A state that is read back (the steady RestartState, the
// checkpoints) is always double, bit for bit.
#pragma once

#include "dynstab/cgns_nodes.hpp"

namespace dynstab::solver {

using FieldPrecision = io::FieldPrecision;

}  // namespace dynstab::solver
