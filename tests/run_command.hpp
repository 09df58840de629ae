// Running a shell command from a test (the dynstab CLI, cgnscheck, checkMesh, ...).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace dynstab::test {

struct CommandResult {
  int status = -1;     // exit status, or -1 if it could not run or did not exit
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

/// The output of a command line; its exit status (or -1) into `status`.
inline std::string run(const std::string& command, int& status) {
  CommandResult r = run_command(command);
  status = r.status;
  return r.output;
}

/// `cgnscheck -w3` (every warning level) of a CGNS file: its output, and whether it exited 0
/// with neither a warning nor an error.
struct CgnsCheck {
  std::string output;
  bool clean = false;
};
inline CgnsCheck cgnscheck_strict(const std::string& file) {
  const CommandResult r = run_command("cgnscheck -w3 " + file);
  return {r.output, r.status == 0 && r.output.find("WARNING") == std::string::npos &&
                        r.output.find("ERROR") == std::string::npos};
}

/// True if `program` is on the PATH (or is an executable path).
inline bool have_program(const std::string& program) {
  return run_command("command -v " + program + " >/dev/null").status == 0;
}

}  // namespace dynstab::test
