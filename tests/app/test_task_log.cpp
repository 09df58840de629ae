// A task's progress: every line in its own log file, and on the terminal led by its short
// name when several tasks run at once (two solves under -j 2 stay readable).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <algorithm>
#include <unistd.h>

#include "dynstab/atomic_file.hpp"
#include "pipeline.hpp"
#include "task_log.hpp"
#include "dynstab/errors.hpp"

namespace fs = std::filesystem;
using namespace dynstab::app;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dynstab_task_log_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}


}  // namespace

TEST(TaskShortName, NamesTheMemberAndTheStageFolderWithoutTheCaseName) {
  const fs::path root = "/runs/table";
  const std::vector<fs::path> members = {root / "table-mach1.3", root / "table-mach2.5"};
  const std::string prefix = member_folder_prefix(members, root);
  EXPECT_EQ(prefix, "table-");
  EXPECT_EQ(task_short_name(root / "table-mach1.3" / "steady", "steady", root, prefix), "mach1.3/steady");
  EXPECT_EQ(task_short_name(root / "table-mach2.5" / "steady_alpha-2_phi0", "steady", root, prefix),
            "mach2.5/steady_alpha-2_phi0");
  EXPECT_EQ(task_short_name(root / "table-mach1.3" / "motion_crrm", "motion", root, prefix), "mach1.3/motion_crrm");
  EXPECT_EQ(task_short_name(root / "table-mach1.3", "mesh", root, prefix), "mach1.3/mesh");
  EXPECT_EQ(task_short_name(root, "summary", root, prefix), "summary");
  // A case name with dashes, several swept keys: the common start ends at the case name.
  const fs::path r2 = "/out";
  const std::vector<fs::path> m2 = {r2 / "my-case-alpha_deg0-alpha0_deg0", r2 / "my-case-alpha_deg5-alpha0_deg5"};
  EXPECT_EQ(member_folder_prefix(m2, r2), "my-case-");
  // No sweep: nothing to leave out.
  EXPECT_EQ(member_folder_prefix({}, root), "");
  EXPECT_EQ(task_short_name(root / "motion_harmonic_pitch", "motion", root, ""), "motion_harmonic_pitch");
}

TEST(TaskLog, WritesEveryLineToItsFileAndAppendsOnTheNextRun) {
  const fs::path d = fresh("file");
  {
    const TaskLog log(d / "steady.log", "[m/steady] ");
    std::fprintf(log.stream(), "step %d\n", 1);
    std::fprintf(log.stream(), "part ");
    std::fprintf(log.stream(), "of a line\nunfinished");
  }
  EXPECT_EQ(dynstab::read_file(d / "steady.log"), "step 1\npart of a line\nunfinished\n");  // no prefix in the file
  {
    const TaskLog log(d / "steady.log", "");
    std::fprintf(log.stream(), "resumed\n");
  }
  EXPECT_EQ(dynstab::read_file(d / "steady.log"), "step 1\npart of a line\nunfinished\nresumed\n");
  EXPECT_THROW(TaskLog(d / "no_such_folder" / "x.log", ""), dynstab::IoError);
}

// Two tasks at once through the pipeline: each writes its own log; the terminal lines of
// both are whole and each is led by its task's name.
TEST(TaskLog, UnderTwoJobsEveryTerminalLineNamesItsTask) {
  const fs::path d = fresh("jobs");
  Pipeline p;
  for (const std::string m : {"case-a", "case-b"}) {
    Task t;
    t.label = "steady " + m;
    t.stage = "steady";
    t.dir = d / m / "steady";
    t.outputs = {"out.txt"};
    t.action = [](const TaskContext& ctx) {
      for (int i = 0; i < 200; ++i) std::fprintf(ctx.out, "  step %d of %s\n", i, ctx.task.label.c_str());
      dynstab::write_file_atomic(ctx.task.dir / "out.txt", "x");
    };
    p.add(std::move(t));
  }
  for (const std::string m : {"case-a", "case-b"}) {  // one derive per member names the members
    Task t;
    t.label = "derive " + m;
    t.stage = "derive";
    t.dir = d / m;
    t.deps = {m == "case-a" ? 0 : 1};
    t.outputs = {"derivatives.csv"};
    t.action = [](const TaskContext& ctx) { dynstab::write_file_atomic(ctx.task.dir / "derivatives.csv", "q\n"); };
    p.add(std::move(t));
  }
  // The terminal is this process's stdout: send it to a file for the run.
  const fs::path terminal = d / "terminal.txt";
  std::fflush(stdout);
  const int saved = ::dup(1);
  std::FILE* f = std::fopen(terminal.c_str(), "w");
  ::dup2(::fileno(f), 1);
  std::ostringstream progress;
  const PipelineResult r = p.execute(2, 2, {}, progress);
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  std::fclose(f);
  ASSERT_TRUE(r.ok());
  std::ifstream in(terminal);
  std::string line;
  std::set<std::string> names;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    const std::string member = line.rfind("[a/steady]   step ", 0) == 0 ? "a" : line.rfind("[b/steady]   step ", 0) == 0 ? "b" : "";
    ASSERT_FALSE(member.empty()) << line;
    EXPECT_NE(line.find(" of steady case-" + member), std::string::npos) << line;  // whole, never mixed
    names.insert(member);
  }
  EXPECT_EQ(lines, 400);
  EXPECT_EQ(names.size(), 2u);
  const std::string a = dynstab::read_file(d / "case-a" / "steady" / "steady.log");
  EXPECT_EQ(a.rfind("  step 0 of steady case-a\n", 0), 0u) << a;
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 200);
}
