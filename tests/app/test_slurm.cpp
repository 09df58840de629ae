// The Slurm batch scripts of a plan (app/slurm.hpp): waves in dependency order, one array
// element per task, each wave after the last. The scripts run on a real Slurm in the
// `slurm_sweep` test (tests/app/slurm_sweep.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "case.hpp"
#include "dynstab/errors.hpp"
#include "plan.hpp"
#include "slurm.hpp"

namespace dynstab::app {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SlurmScripts, RunEachWaveAfterTheOneItReadsFrom) {
  const fs::path dir = fs::temp_directory_path() / "dynstab_slurm_scripts";
  fs::remove_all(dir);
  const Case c = load_case(CaseFile::parse("[case]\nname = \"s\"\n[mesh]\nlevel = 0\n[flow]\nmach = 2.0\n"
                                           "[sweep.flow]\nmach = [2.0, 2.5]\n",
                                           "s.toml"),
                           "s", dir / "out");
  const Pipeline p = plan_case(c, StageName::derive);
  const auto plan = p.plan({});
  // geometry -> mesh -> two steady solves -> two derivations -> the summary.
  const auto waves = task_waves(p, plan);
  ASSERT_EQ(waves.size(), 5u);
  EXPECT_EQ(waves[0].size(), 1u);
  EXPECT_EQ(waves[1].size(), 1u);
  EXPECT_EQ(waves[2].size(), 2u);
  EXPECT_EQ(waves[3].size(), 2u);
  EXPECT_EQ(waves[4].size(), 1u);
  for (std::size_t w = 0; w < waves.size(); ++w)
    for (int t : waves[w])
      for (int d : p.tasks()[static_cast<std::size_t>(t)].deps)
        for (std::size_t v = w; v < waves.size(); ++v)  // what it reads is in an earlier wave
          EXPECT_EQ(std::count(waves[v].begin(), waves[v].end(), d), 0) << t << " reads " << d;

  SlurmOptions o;
  o.threads = 2;
  o.partition = "short";
  o.dynstab = "/opt/dynstab/bin/dynstab";
  o.run_arguments = {"/cases/s.toml", "--out", "/runs/s"};
  write_slurm_scripts(p, plan, "dynstab-s", o, dir / "slurm");
  const std::string w2 = read(dir / "slurm" / "wave2.sbatch");
  EXPECT_NE(w2.find("#SBATCH --array=0-1\n"), std::string::npos);
  EXPECT_NE(w2.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_NE(w2.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(w2.find("tasks=(" + std::to_string(waves[2][0]) + " " + std::to_string(waves[2][1]) + ")"),
            std::string::npos);
  EXPECT_NE(w2.find("srun --ntasks=1 --cpus-per-task=2 '/opt/dynstab/bin/dynstab' run '/cases/s.toml' '--out' "
                    "'/runs/s' --task \"${tasks[$SLURM_ARRAY_TASK_ID]}\" --threads 2"),
            std::string::npos);
  const std::string submit = read(dir / "slurm" / "submit.sh");
  EXPECT_NE(submit.find("job1=$(sbatch --parsable --dependency=afterok:\"${job0%%;*}\""), std::string::npos);
  // The summary runs after failures too: its wave waits for the last to end, not succeed.
  EXPECT_NE(submit.find("job4=$(sbatch --parsable --dependency=afterany:\"${job3%%;*}\""), std::string::npos);
  EXPECT_TRUE((fs::status(dir / "slurm" / "submit.sh").permissions() & fs::perms::owner_exec) != fs::perms::none);

  // Two processes per task: an MPI run of each, started through PMIx.
  o.ranks = 2;
  write_slurm_scripts(p, plan, "dynstab-s", o, dir / "slurm2");
  const std::string mpi_wave = read(dir / "slurm2" / "wave2.sbatch");
  EXPECT_NE(mpi_wave.find("#SBATCH --ntasks=2\n"), std::string::npos);
  EXPECT_NE(mpi_wave.find("srun --ntasks=2 --mpi=pmix --cpus-per-task=2 "), std::string::npos) << mpi_wave;
  o.ranks = 0;
  EXPECT_THROW(write_slurm_scripts(p, plan, "dynstab-s", o, dir / "slurm3"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dynstab::app
