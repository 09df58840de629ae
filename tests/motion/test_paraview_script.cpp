// scripts/paraview_view.py, the ParaView picture of a run, on a level-0 run of `dynstab solve`
// (a few steady iterations and a short roll): it writes a PNG of the steady solution of the
// size asked for, with the projectile and the plane in it, one PNG per frame of a motion's
// series, and refuses an array the file does not have. Skipped where pvbatch or xvfb-run
// is missing (packages paraview, python3-paraview, xvfb: scripts/setup).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;
using dynstab::test::have_program;
using dynstab::test::run;

// The first 24 bytes of a PNG: its signature, then IHDR's width and height (big-endian).
struct PngHeader {
  bool signature = false;
  std::uint32_t width = 0, height = 0;
};

PngHeader png_header(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> b{};
  in.read(reinterpret_cast<char*>(b.data()), b.size());
  const std::array<unsigned char, 8> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  PngHeader h;
  h.signature = in && std::equal(signature.begin(), signature.end(), b.begin());
  const auto be32 = [&](int at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 | std::uint32_t(b[at + 2]) << 8 | b[at + 3];
  };
  h.width = be32(16);
  h.height = be32(20);
  return h;
}

// What png_probe.py reads in the picture: the fraction of pixels unlike the corner one and
// the number of colours.
struct PngContent {
  double covered = 0;
  long colours = 0;
};

PngContent png_content(const fs::path& file) {
  int status = 0;
  const std::string out =
      run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) + "/tests/motion/png_probe.py " + file.string(), status);
  EXPECT_EQ(status, 0) << out;
  std::istringstream in(out);
  std::string word;
  long width = 0, height = 0;
  PngContent c;
  in >> word >> width >> word >> height >> word >> c.covered >> word >> c.colours;
  return c;
}

TEST(ParaViewScript, PicturesTheSteadySolutionAndEveryFrameOfAMotionOfALevel0Run) {
  if (!have_program("pvbatch") || !have_program("xvfb-run")) GTEST_SKIP() << "pvbatch or xvfb-run missing";
  const fs::path dir = fs::path(DYNSTAB_BINARY_DIR) / "tests_out" / "motion" / "ParaViewScript";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "finner.toml") << R"([case]
name = "finner_view"
[mesh]
level = 0
[flow]
mach = 1.89
[solver]
max_iterations = 20
print_interval = 10
threads = 1
[motion.crrm]
type = "constant_roll_rate"
method = "explicit"
alpha_deg = 2.0
rate = 0.5
roll_angle_deg = 1.0
frames = 2
)";
  const fs::path out = dir / "run";
  int status = 0;
  const std::string log = run(std::string(DYNSTAB_BINARY_DIR) + "/app/dynstab solve " + (dir / "finner.toml").string() +
                                  " --out " + out.string(),
                              status);
  ASSERT_EQ(status, 0) << log;
  // Its own X authority file: without -f, xvfb-run makes and removes a temporary folder of
  // its own, which once failed to clean up beside another X server starting.
  const std::string script = "xvfb-run -a -f " + (dir / "xauthority").string() + " pvbatch " +
                             std::string(DYNSTAB_SOURCE_DIR) + "/scripts/paraview_view.py ";

  // The steady solution: a PNG of the size asked for, not blank (the plane and the body in
  // their colour maps: many colours). On a heavily loaded machine Debian's pvbatch now and
  // then aborts at start with "bad X server connection" although the virtual X server
  // accepts other clients: that is the environment, not the script, so it is tried four
  // times, a few seconds apart, and, failing so each time, the test is skipped saying so.
  bool x_refused = false;
  const auto view = [&](const std::string& arguments) {
    std::string output;
    for (int attempt = 0; attempt < 4; ++attempt) {
      if (attempt > 0) run("sleep 3", status);
      output = run(script + arguments, status);
      x_refused = status != 0 && output.find("bad X server connection") != std::string::npos;
      if (!x_refused) break;
    }
    return output;
  };
  const std::string x_skip = "pvbatch could not connect to the virtual X server four times (xvfb-run)";
  const fs::path steady_png = dir / "steady.png";
  const std::string steady = view(out.string() + " --size 640 320 --out " + steady_png.string());
  if (x_refused) GTEST_SKIP() << x_skip;
  ASSERT_EQ(status, 0) << steady;
  ASSERT_TRUE(fs::exists(steady_png)) << steady;
  const PngHeader h = png_header(steady_png);
  EXPECT_TRUE(h.signature);
  EXPECT_EQ(h.width, 640u);
  EXPECT_EQ(h.height, 320u);
  const PngContent c = png_content(steady_png);
  EXPECT_GT(c.covered, 0.05) << "the picture is almost uniform";
  EXPECT_GT(c.colours, 256) << "too few colours for two colour maps";

  // The motion's series: one PNG per frame, named by frame, as many as VTK's reader finds.
  const std::string series = run("/usr/bin/python3 " + std::string(DYNSTAB_SOURCE_DIR) + "/tests/motion/read_series.py " +
                                     (out / "motion_crrm" / "solution.cgns").string(),
                                 status);
  ASSERT_EQ(status, 0) << series;
  std::istringstream first_line(series);
  std::string word;
  int n_frames = 0;
  first_line >> word >> n_frames;
  ASSERT_EQ(word, "steps") << series;
  const std::string frames =
      view(out.string() + " --motion crrm --every-frame --size 320 160 --out " + (dir / "crrm.png").string());
  if (x_refused) GTEST_SKIP() << x_skip;
  ASSERT_EQ(status, 0) << frames;
  int pictures = 0;
  for (int k = 0; fs::exists(dir / ("crrm_00" + std::to_string(k) + ".png")); ++k) {
    EXPECT_EQ(png_header(dir / ("crrm_00" + std::to_string(k) + ".png")).width, 320u);
    ++pictures;
  }
  EXPECT_GE(n_frames, 3);  // step 0, every steps/frames steps, the last
  EXPECT_EQ(pictures, n_frames) << frames;

  // An array the file does not have: an error naming it, no picture.
  const std::string bad = view(out.string() + " --volume-field Vorticity --out " + (dir / "bad.png").string());
  if (x_refused) GTEST_SKIP() << x_skip;
  EXPECT_NE(status, 0) << bad;
  EXPECT_NE(bad.find("Vorticity"), std::string::npos) << bad;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

}  // namespace
