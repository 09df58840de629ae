// Where a running task's progress goes: every line into its own log file in its folder
// (<stage>.log, appended to, so a resumed task's log keeps what came before), and to the
// terminal, each line led by the task's short name when several tasks run at once, so the
// iteration lines of two solves under -j 2 can be told apart.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace dynstab::app {

class TaskLog {
 public:
  /// Opens (appends to) `file`; `prefix` leads every terminal line (empty: none).
  /// Throws IoError when the file cannot be opened.
  TaskLog(const std::filesystem::path& file, std::string prefix);
  TaskLog(const TaskLog&) = delete;
  TaskLog& operator=(const TaskLog&) = delete;
  ~TaskLog();

  /// The stream the task prints to (whole lines reach the terminal and the file).
  std::FILE* stream() const { return stream_; }

 private:
  struct Sink;
  Sink* sink_ = nullptr;
  std::FILE* stream_ = nullptr;
};

/// "<member>/<stage folder>" of a task, relative to `root` (the case's output folder), with
/// `member_prefix` (the "<case name>-" that every member folder starts with) left out:
/// "mach1.3/steady", "motion_harmonic_pitch", "mesh".
std::string task_short_name(const std::filesystem::path& task_dir, const std::string& stage,
                            const std::filesystem::path& root, const std::string& member_prefix);

/// The "<case name>-" that the member folders right under `root` share (empty when none has
/// a '-'): their common start, cut after its last '-'. Give one folder per member (the
/// derive tasks'), not shared tasks' folders, so that the common start ends in the name.
std::string member_folder_prefix(const std::vector<std::filesystem::path>& task_dirs,
                                 const std::filesystem::path& root);

}  // namespace dynstab::app
