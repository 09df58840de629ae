// residuals.csv: written and read back to the value, an unknown value an empty field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dynstab/errors.hpp"
#include "dynstab/residual_history.hpp"

namespace fs = std::filesystem;
using namespace dynstab::io;

TEST(ResidualHistory, RoundTripsItsRowsWithUnknownValuesEmpty) {
  const fs::path p = fs::temp_directory_path() / ("dynstab_residuals_" + std::to_string(::getpid()) + ".csv");
  ResidualHistory h;
  ResidualRow a;
  a.iteration = 0;
  a.residual = {1.25, 0.5, 3e-17, 2e-17, 0.75};
  a.cfl = 5.0;
  h.append(a);
  ResidualRow b;
  b.iteration = 1;
  b.residual[0] = 0.125;
  b.load_change = 1e-6;
  h.append(b);
  write_residual_history(p, h);
  std::ifstream in(p);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(header, "iteration,density,x_momentum,y_momentum,z_momentum,energy,cfl,load_change");
  EXPECT_EQ(first, "0,1.25,0.5,3e-17,2e-17,0.75,5,");
  EXPECT_EQ(second, "1,0.125,,,,,,1e-06");
  const ResidualHistory r = read_residual_history(p);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(*r.rows[0].residual[2], 3e-17);
  EXPECT_FALSE(r.rows[1].residual[1].has_value());
  EXPECT_FALSE(r.rows[1].cfl.has_value());
  EXPECT_EQ(*r.rows[1].load_change, 1e-6);
  ResidualHistory t = r;
  t.truncate_after(0);
  EXPECT_EQ(t.rows.size(), 1u);
  // A broken row is refused with the file and the row named.
  std::ofstream(p, std::ios::app) << "2,abc,,,,,,\n";
  try {
    read_residual_history(p);
    FAIL() << "accepted a row that is not a number";
  } catch (const dynstab::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("row 4"), std::string::npos) << e.what();
  }
  fs::remove(p);
}
