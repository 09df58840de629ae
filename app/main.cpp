// dynstab: geometry -> mesh -> moving-mesh Euler -> dynamic stability derivatives.
// One subcommand per stage; `run` chains them. Library errors are typed exceptions that
// this file alone maps to exit codes (see dynstab/errors.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "case.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/version.hpp"
#include "stages.hpp"

namespace {

struct Args {
  std::string case_path;
  std::string out;
  bool force = false;
};

void add_case_options(CLI::App* cmd, Args& a) {
  cmd->add_option("case", a.case_path, "case file (TOML)")->required();
  cmd->add_option("--out", a.out, "output folder (default: runs/<case name>/)");
  cmd->add_flag("--force", a.force, "run even if the outputs are up to date");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dynstab;
  CLI::App cli{"dynstab: dynamic stability derivatives of finned projectiles by prescribed-motion Euler CFD"};
  cli.set_version_flag("--version", std::string(version()));
  cli.require_subcommand(1);
  Args a;
  auto* geometry = cli.add_subcommand("geometry", "build the parametric geometry (STEP, STL, geometry.json)");
  auto* mesh = cli.add_subcommand("mesh", "generate the CH-topology hex mesh (mesh.cgns)");
  auto* solve = cli.add_subcommand("solve", "solve the Euler equations (steady start and motions)");
  auto* derive = cli.add_subcommand("derive", "derive the stability derivatives from the load histories");
  auto* run = cli.add_subcommand("run", "run the whole chain, skipping stages that are up to date");
  for (auto* cmd : {geometry, mesh, solve, derive, run}) add_case_options(cmd, a);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }

  try {
    const app::Case c = app::load_case(a.case_path, a.out);
    app::StageOptions options;
    options.force = a.force;
    if (geometry->parsed()) {
      app::run_geometry_stage(c, options);
    } else if (mesh->parsed()) {
      throw NotImplementedError("dynstab mesh: the mesh stage is not built yet");
    } else if (solve->parsed()) {
      throw NotImplementedError("dynstab solve: the solver stage is not built yet");
    } else if (derive->parsed()) {
      throw NotImplementedError("dynstab derive: the post-processing stage is not built yet");
    } else if (run->parsed()) {
      app::run_geometry_stage(c, options);
      throw NotImplementedError("dynstab run: only the geometry stage exists so far; it is done");
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "dynstab: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynstab: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
