// The convergence plot of a solve's residuals.csv: drawn with and without a load change
// (a run shorter than its convergence window has none), its normalisers the largest of the
// first five rows, and a file that is not a residual history refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "dynstab/atomic_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"

namespace fs = std::filesystem;
namespace pp = dynstab::postproc;

namespace {

fs::path fresh() {
  const fs::path d = fs::temp_directory_path() / ("dynstab_convergence_plot_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}


constexpr const char* header = "iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change\n";

}  // namespace

TEST(ConvergencePlot, DrawsTheResidualsWithOrWithoutALoadChange) {
  const fs::path d = fresh();
  std::string rows = header;
  for (int k = 1; k <= 30; ++k) {
    const double r = std::pow(0.8, k);
    rows += std::to_string(k) + "," + std::to_string(r) + "," + std::to_string(2 * r) + ",1e-17,1e-17," +
            std::to_string(r) + ",5," + (k >= 20 ? std::to_string(r * 1e-3) : "") + "\n";
  }
  std::ofstream(d / "residuals.csv") << rows;
  const auto files = pp::plot_convergence(d / "residuals", d / "residuals.csv", "steady", pp::gnuplot_available());
  EXPECT_EQ(dynstab::read_file(d / "residuals.csv"), rows);  // the history itself is the plot's data
  const std::string gp = dynstab::read_file(d / "residuals.gp");
  EXPECT_NE(gp.find("every ::0::4 using 2"), std::string::npos) << gp;  // normalised by the first five rows
  EXPECT_NE(gp.find("axes x1y2"), std::string::npos) << gp;
  if (pp::gnuplot_available()) {
    ASSERT_EQ(files.size(), 3u);
    EXPECT_GT(fs::file_size(d / "residuals.png"), 1000u);
  }
  // Twelve rows, no full window: no load change, still a picture.
  std::string short_rows = header;
  for (int k = 1; k <= 12; ++k) short_rows += std::to_string(k) + ",0.5,0.5,0.5,0.5,0.5,5,\n";
  std::ofstream(d / "short.csv") << short_rows;
  pp::plot_convergence(d / "short", d / "short.csv", "motion", pp::gnuplot_available());
  EXPECT_EQ(dynstab::read_file(d / "short.gp").find("axes x1y2"), std::string::npos);
  if (pp::gnuplot_available()) {
    EXPECT_GT(fs::file_size(d / "short.png"), 1000u);
  }
  // Not a residual history: refused, naming the file.
  std::ofstream(d / "forces.csv") << "step,time,CA\n1,0,0.5\n";
  EXPECT_THROW(pp::plot_convergence(d / "bad", d / "forces.csv", "x"), dynstab::IoError);
  fs::remove_all(d);
}
