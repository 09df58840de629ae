// The motion tests run on one OpenMP thread, as the solver's do (CI runs two test binaries at
// once on two cores, and oversubscribed barriers cost more than the small meshes' work).
#include <gtest/gtest.h>

#include "dynstab/solver/parallel.hpp"

namespace {
struct OneThread : ::testing::Environment {
  void SetUp() override { dynstab::solver::set_threads(1); }
};
[[maybe_unused]] const auto* const one_thread = ::testing::AddGlobalTestEnvironment(new OneThread);
}  // namespace
