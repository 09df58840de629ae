// Test support: a scratch folder per test and running an external tool.
#pragma once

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

struct CommandResult {
  int status = -1;     // exit status, or -1 if it could not run
  std::string output;  // stdout and stderr together
};

/// Runs a shell command line and captures its output.
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

/// True if `program` is on the PATH (or is an executable path).
inline bool have_program(const std::string& program) {
  return run_command("command -v " + program + " >/dev/null").status == 0;
}

}  // namespace dynstab::mesh::test
