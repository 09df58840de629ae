// The stage commands of the dynstab executable: each reads its inputs from the case's
// output folder, skips itself when its manifest says it is up to date, and writes its
// outputs and manifest atomically.
#pragma once

#include "case.hpp"

namespace dynstab::app {

struct StageOptions {
  bool force = false;  // run even when the manifest says the outputs are up to date
};

/// Returns true when the stage ran, false when it was up to date and skipped.
bool run_geometry_stage(const Case& c, const StageOptions& options);

}  // namespace dynstab::app
