// Test support: a scratch folder per test and running an external tool.
#pragma once

#include "run_command.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace dynstab::mesh::test {

/// An empty folder under the build tree for the current test.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(DYNSTAB_BINARY_DIR) / "tests_out" / "mesh_io" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

using dynstab::test::CommandResult;
using dynstab::test::have_program;
using dynstab::test::run_command;

}  // namespace dynstab::mesh::test
