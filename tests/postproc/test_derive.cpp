// The derive stage on a synthetic case: steady, harmonic pitch, CPRM and CRRM runs of a
// linear model with per-patch loads; and the [derive] table.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "dynstab/atomic_file.hpp"
#include "dynstab/case_file.hpp"
#include "dynstab/errors.hpp"
#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;
namespace fs = std::filesystem;

namespace {

synth::LinearModel model() {
  synth::LinearModel m;
  m.x_ref = 5.5;
  m.CA0 = 0.45;
  m.CN_alpha = 11.78;
  m.CN_q = 90.0;
  m.CN_alphadot = 30.0;
  m.Cm_alpha = -28.0;
  m.Cm_q = -300.0;
  m.Cm_alphadot = -78.0;
  return m;
}

/// Splits every total of `h` into patches: fins carry `fin_share`, the rest nose and body.
pp::LoadHistory with_patches(const pp::LoadHistory& h, double fin_share) {
  const std::vector<std::string> fam = {"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"};
  auto out = dynstab::io::make_load_history(fam, h.n_rows());
  for (std::size_t c = 0; c < 13; ++c) out.values[c] = h.values[c];
  for (auto coef : dynstab::loads::coefficient_names) {
    const auto& total = h.column(coef);
    for (std::size_t r = 0; r < total.size(); ++r) {
      for (int f = 1; f <= 4; ++f) out.column("fin" + std::to_string(f) + "." + std::string(coef))[r] = fin_share * total[r] / 4;
      out.column("nose." + std::string(coef))[r] = 0.7 * (1 - fin_share) * total[r];
      out.column("body." + std::string(coef))[r] = 0.3 * (1 - fin_share) * total[r];
    }
  }
  return out;
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("dynstab_postproc_derive_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const pp::DerivativeRow* find_row(const std::vector<pp::DerivativeRow>& rows, pp::Quantity q, pp::Method m,
                                  double cg = NAN) {
  for (const auto& r : rows) {
    if (r.quantity == q && r.method == m && (std::isnan(cg) || std::abs(r.cg_xD - cg) < 1e-12)) return &r;
  }
  ADD_FAILURE() << "no row " << pp::to_string(q) << " " << pp::to_string(m);
  return nullptr;
}

double find(const std::vector<pp::DerivativeRow>& rows, pp::Quantity q, pp::Method m, double cg = NAN) {
  const pp::DerivativeRow* r = find_row(rows, q, m, cg);
  return r ? r->value : NAN;
}

/// The number printed right after `marker` in a plot script (a title, a line's slope).
double number_after(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no '" << marker << "' in\n" << text;
    return NAN;
  }
  return std::strtod(text.c_str() + at + marker.size(), nullptr);
}

bool is_nonempty_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic + 1, 3) == "PNG" && fs::file_size(p) > 1000;
}

}  // namespace

TEST(Derive, AppliesEveryMethodAndWritesTheTablesAndPlots) {
  const auto m = model();
  const double mach = 1.89;
  pp::DeriveInputs in;
  in.run = {"quickstart", mach, 0.0, 5.5, 1, 300000};

  synth::PitchMotion still = synth::constant_pitch(5.5, mach, 0.0, 0.0);
  in.steady = synth::pitch_history(m, still, 0.1, 10);
  in.steady_wall_s = 10.0;

  pp::HarmonicInput h;
  h.name = "harmonic";
  h.motion.amplitude_deg = 1.0;
  h.motion.reduced_frequency = 0.1;
  h.motion.mach = mach;
  h.history = with_patches(
      synth::pitch_history(m, synth::harmonic_pitch(5.5, mach, 0.0, 1.0, 0.1), h.motion.period() / 500.3, 1501), 0.8);
  h.wall_s = 100.0;
  in.harmonic.push_back(h);

  pp::RateInput cprm{"cprm", {}, 50.0};
  for (double q : {-0.002, -0.003}) {
    const double duration = 2.0 * synth::deg / (2.0 * mach * std::abs(q));
    cprm.runs.push_back(with_patches(synth::pitch_history(m, synth::constant_pitch(5.5, mach, 2.0, q), duration / 500, 500), 0.8));
  }
  in.cprm.push_back(cprm);

  pp::RateInput crrm{"crrm", {}, 20.0};
  for (double p : {0.005, 0.01}) {
    auto r = dynstab::io::make_load_history({}, 601);
    const double duration = 30.0 * synth::deg / (2.0 * mach * p);
    for (std::size_t i = 0; i < r.n_rows(); ++i) {
      r.column("time")[i] = duration * i / 600.0;
      r.column("phi_deg")[i] = 30.0 * i / 600.0;
      r.column("p_star")[i] = p;
      r.column("Cl")[i] = -22.4 * p;
    }
    crrm.runs.push_back(r);
  }
  in.crrm.push_back(crrm);

  pp::DeriveConfig config;
  config.cg_stations = {5.0, 6.0, 6.5};
  config.plots = pp::gnuplot_available();
  const auto dir = scratch();
  const auto res = pp::derive(in, config, dir);

  const double damping = m.Cm_q + m.Cm_alphadot;
  EXPECT_NEAR(find(res.rows, pp::Quantity::CA, pp::Method::static_run), 0.45, 1e-12);
  EXPECT_NEAR(find(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq), damping, 1e-6 * 378);
  EXPECT_NEAR(find(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_fourier), damping, 1e-5 * 378);
  EXPECT_NEAR(find(res.rows, pp::Quantity::Cm_alpha, pp::Method::harmonic_lsq), m.Cm_alpha, 1e-6 * 28);
  // CPRM read at the runs' end, α = 0 (the default target).
  EXPECT_NEAR(find(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cprm), damping, 1e-6 * 378);
  // CRRM: 30° at α = 0 is shorter than a fin passage, so the auto window averages after 10°.
  EXPECT_NEAR(find(res.rows, pp::Quantity::Clp, pp::Method::crrm), -22.4, 1e-9);
  for (const auto& r : res.rows) {
    if (r.method == pp::Method::cprm) {
      EXPECT_EQ(r.wall_s, 50.0);
    }
    if (r.method == pp::Method::static_run) {
      EXPECT_EQ(r.cells, 300000);
    }
  }

  // The normal-force damping of the model, CNq + CNα̇ = 120, by both fits (Eq. 3.8 on CN).
  EXPECT_NEAR(find(res.rows, pp::Quantity::CNq_plus_CNalphadot, pp::Method::harmonic_lsq), m.CN_q + m.CN_alphadot,
              1e-6 * 120);
  EXPECT_NEAR(find(res.rows, pp::Quantity::CNq_plus_CNalphadot, pp::Method::harmonic_fourier), m.CN_q + m.CN_alphadot,
              1e-5 * 120);

  // CG transfer: the table's rows equal transfer_pitch of the fitted derivatives.
  const pp::PitchDerivatives about{5.5, m.CN_alpha, m.Cm_alpha, m.CN_q + m.CN_alphadot, damping};
  for (double x : config.cg_stations) {
    EXPECT_NEAR(find(res.transferred, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq, x),
                pp::transfer_pitch(about, x).Cm_damping, 1e-5 * 378);
    EXPECT_NEAR(find(res.transferred, pp::Quantity::CNq_plus_CNalphadot, pp::Method::harmonic_lsq, x),
                pp::transfer_pitch(about, x).CN_damping, 1e-5 * 120);
  }

  // Each row beside the nearest published value (data/reference/): at M 1.89 and CG 5.5 D,
  // the free-flight Table IX group at M 1.832 (Cmq + Cmα̇ −377.7, Cmα −27.976, Clp −22.4);
  // none for the static Cm or for CNq + CNα̇: empty, not 0.
  const pp::DerivativeRow* pitch = find_row(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq);
  const pp::DerivativeRow* slope = find_row(res.rows, pp::Quantity::Cm_alpha, pp::Method::harmonic_lsq);
  const pp::DerivativeRow* roll = find_row(res.rows, pp::Quantity::Clp, pp::Method::crrm);
  const pp::DerivativeRow* moment = find_row(res.rows, pp::Quantity::Cm, pp::Method::static_run);
  const pp::DerivativeRow* normal = find_row(res.rows, pp::Quantity::CNq_plus_CNalphadot, pp::Method::harmonic_lsq);
  ASSERT_TRUE(pitch && slope && roll && moment && normal);
  EXPECT_EQ(pitch->reference_value, -377.7);
  EXPECT_EQ(slope->reference_value, -27.976);
  EXPECT_EQ(roll->reference_value, -22.4);
  for (const auto* r : {pitch, slope, roll}) {
    EXPECT_NE(r->reference_source.find("Dupuis&Hathaway 1997, Table IX"), std::string::npos) << r->reference_source;
    EXPECT_NE(r->reference_source.find("M 1.832"), std::string::npos) << r->reference_source;
  }
  for (const auto* r : {moment, normal}) {
    EXPECT_TRUE(std::isnan(r->reference_value)) << pp::to_string(r->quantity);
    EXPECT_EQ(r->reference_source, "");
  }

  // Components: fins carry 80 % of every derivative.
  double fins = NAN, total = NAN;
  for (const auto& v : res.components) {
    if (v.quantity != pp::Quantity::Cmq_plus_Cmalphadot || v.method != pp::Method::harmonic_lsq) continue;
    if (v.component == "fins") fins = v.value;
    if (v.component == "total") total = v.value;
  }
  EXPECT_NEAR(fins, 0.8 * total, 1e-9 * 378);

  for (const char* f : {"derivatives.csv", "derivatives.json", "derivative_components.csv", "cg_transfer.csv",
                        "harmonic_periods.csv", "harmonic_hysteresis_Cm.csv", "cprm_Cm.csv", "crrm_Cl.csv",
                        "cg_components_damping.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  if (config.plots) {
    for (const char* f : {"cg_components_damping.png", "harmonic_hysteresis_Cm.png", "cprm_Cm.png", "crrm_Cl.png"})
      EXPECT_TRUE(is_nonempty_png(dir / f)) << f;
  }
  // The numbers the plots print are the table's (to the 6 digits printed), and the loop's
  // reference slope is the Cm_alpha row's reference.
  const std::string loop = dynstab::read_file(dir / "harmonic_hysteresis_Cm.gp");
  const double lsq_pitch = find(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq);
  const double fourier_pitch = find(res.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_fourier);
  EXPECT_NEAR(number_after(loop, "Cmq + Cm_alphadot [1/rad of q* = qD/(2V)]: LSQ "), lsq_pitch, 5e-6 * 378);
  EXPECT_NEAR(number_after(loop.substr(loop.find("Cmq + Cm_alphadot")), ", Fourier "), fourier_pitch, 5e-6 * 378);
  EXPECT_NEAR(number_after(loop, "Cm_alpha [1/rad]: LSQ "), slope->value, 5e-6 * 28);
  EXPECT_EQ(number_after(loop, "reference_slope(a) = mean + "), slope->reference_value);
  EXPECT_EQ(number_after(loop, "fitted_slope(a) = mean + "), slope->value);  // written in full
  const std::string roll_plot = dynstab::read_file(dir / "crrm_Cl.gp");
  EXPECT_NEAR(number_after(roll_plot, "Clp = "), roll->value, 5e-6 * 22.4);
  EXPECT_NE(roll_plot.find("[1/rad of p* = pD/(2V)], Eq. 3.16 from p* = 0.005, 0.01"), std::string::npos) << roll_plot;
  // The line's intercept Cl0 is 0 for this model (to round-off), its slope the table's Clp.
  const std::string line = roll_plot.substr(roll_plot.find("clp_line(p) = "));
  EXPECT_NEAR(number_after(line, "clp_line(p) = "), 0.0, 1e-12);
  EXPECT_EQ(number_after(line, " + "), roll->value);

  const auto back = pp::parse_derivatives_csv(dynstab::read_file(dir / "derivatives.csv"), "derivatives.csv");
  EXPECT_EQ(back.size(), res.rows.size());
  for (std::size_t i = 0; i < back.size() && i < res.rows.size(); ++i) {
    EXPECT_EQ(back[i].value, res.rows[i].value) << i;
    EXPECT_TRUE(back[i].reference_value == res.rows[i].reference_value ||
                (std::isnan(back[i].reference_value) && std::isnan(res.rows[i].reference_value)))
        << i;
    EXPECT_EQ(back[i].reference_source, res.rows[i].reference_source) << i;
  }
  const std::string periods = dynstab::read_file(dir / "harmonic_periods.csv");
  EXPECT_NE(periods.find("harmonic,Cm,2,"), std::string::npos) << periods;
  EXPECT_NE(periods.find("harmonic,CN,all,"), std::string::npos);
  const std::string text = pp::format_derivatives_text(res.rows);
  EXPECT_NE(text.find("Cmq_plus_Cmalphadot"), std::string::npos);
  EXPECT_NE(text.find("crrm"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Derive, NamesTheMotionWhoseRunIsBad) {
  pp::DeriveInputs in;
  in.run = {"c", 1.89, 0.0, 5.5};
  pp::HarmonicInput h;
  h.name = "pitch_k01";
  h.motion.mach = 1.89;
  h.history = dynstab::io::make_load_history({}, 3);
  h.history.column("time") = {0.0, 0.1, 0.2};
  for (std::size_t i = 0; i < 3; ++i) {
    h.history.column("alpha_deg")[i] = std::sin(h.motion.omega() * h.history.column("time")[i]);
  }
  in.harmonic.push_back(h);
  const auto dir = scratch();
  try {
    pp::derive(in, {}, dir);
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("harmonic motion 'pitch_k01'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("whole period"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "derivatives.csv"));  // nothing half-written
  fs::remove_all(dir);
}

TEST(DeriveConfig, ReadsTheDeriveTableAndRejectsUnknownKeys) {
  const auto file = dynstab::CaseFile::parse(
      "[derive]\ncg_stations = [5.0, 6.0]\nplots = false\n[derive.harmonic]\nskip_periods = 2\n"
      "[derive.roll]\nwindow = \"revolutions\"\n[derive.cprm]\nalpha_deg = 0.5\n",
      "case.toml");
  const auto c = pp::DeriveConfig::from_section(file.section("derive"));
  EXPECT_EQ(c.harmonic.skip_periods, 2);
  EXPECT_FALSE(c.roll_auto);
  EXPECT_EQ(c.roll.window, pp::RollWindow::revolutions);
  EXPECT_EQ(c.cg_stations, (std::vector<double>{5.0, 6.0}));
  EXPECT_EQ(c.cprm_alpha_deg, 0.5);
  EXPECT_FALSE(c.plots);
  EXPECT_NE(c.canonical(), pp::DeriveConfig{}.canonical());
  const auto defaults = pp::DeriveConfig::from_section(dynstab::CaseFile::parse("", "e.toml").section("derive"));
  EXPECT_EQ(defaults.canonical(), pp::DeriveConfig{}.canonical());  // the struct's defaults are the file's

  const auto bad = dynstab::CaseFile::parse("[derive]\nskip_period = 2\n", "case.toml");
  try {
    pp::DeriveConfig::from_section(bad.section("derive"));
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("derive.skip_period"), std::string::npos) << e.what();
  }
  const auto window = dynstab::CaseFile::parse("[derive.roll]\nwindow = \"sometimes\"\n", "case.toml");
  try {
    pp::DeriveConfig::from_section(window.section("derive"));
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("derive.roll.window"), std::string::npos) << e.what();
  }
  const auto unknown = dynstab::CaseFile::parse("[derive.harmonic]\nskip = 2\n", "case.toml");
  try {
    pp::DeriveConfig::from_section(unknown.section("derive"));
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("derive.harmonic.skip"), std::string::npos) << e.what();
  }
}

// The keys of the earlier layout (one flat [derive] table): refused, naming where each key
// is now.
TEST(DeriveConfig, RefusesOldKeyNamesNamingTheirNewPlace) {
  auto error = [](const std::string& text) {
    try {
      pp::DeriveConfig::from_section(dynstab::CaseFile::parse(text, "case.toml").section("derive"));
    } catch (const dynstab::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string window = error("[derive]\nroll_window = \"revolutions\"\n");
  EXPECT_NE(window.find("derive.roll_window"), std::string::npos) << window;
  EXPECT_NE(window.find("[derive.roll] window"), std::string::npos) << window;
  const std::string skip = error("[derive]\nskip_periods = 2\n");
  EXPECT_NE(skip.find("[derive.harmonic] skip_periods"), std::string::npos) << skip;
  const std::string alpha = error("[derive]\ncprm_alpha_deg = 0.5\n");
  EXPECT_NE(alpha.find("[derive.cprm] alpha_deg"), std::string::npos) << alpha;
  const std::string smooth = error("[derive]\ncprm_smooth = true\n");
  EXPECT_NE(smooth.find("[derive.cprm] smooth"), std::string::npos) << smooth;
  const std::string deg = error("[derive]\nroll_skip_deg = 20\n");
  EXPECT_NE(deg.find("[derive.roll] skip_deg"), std::string::npos) << deg;
}

TEST(Derive, HarmonicRunsAboutAnotherCgBecomeCgTransferRowsThatMatchADirectRun) {
  // A sweep over the CG runs its pitch about 5.5 D and derives about 7.5 D; the direct run
  // about 7.5 D (the linear model seen from there) is the independent reference: the
  // damping sums agree exactly in the linear model, Cmα to the O(k²) plunge term
  // 2 d k² (Cmα̇ + d CNα̇) that a transfer cannot know (test_transfer.cpp).
  const auto m = model();
  const double mach = 2.49, k = 0.1, x_run = 5.5, x_cg = 7.5, d = x_cg - x_run;
  auto harmonic = [&](double pivot) {
    pp::HarmonicInput h;
    h.name = "harmonic_pitch";
    h.motion = {0.0, 1.0, k, mach, 0.0};
    // The same body (its model about 5.5 D), pitching about `pivot`, moments about it.
    h.history = synth::pitch_history(m, synth::harmonic_pitch(pivot, mach, 0.0, 1.0, k), h.motion.period() / 400.0, 1201);
    return h;
  };
  pp::DeriveInputs transferred;
  transferred.run = {"cg", mach, 0.0, x_cg, 0, 1000};
  transferred.transfer_harmonic.push_back(harmonic(x_run));
  transferred.transfer_from_cg = x_run;
  transferred.steady_about_transfer_cg = true;
  synth::PitchMotion still = synth::constant_pitch(x_run, mach, 2.0, 0.0);  // 2°: a static CN to move
  transferred.steady = synth::pitch_history(m, still, 0.1, 10);
  pp::DeriveConfig config;
  config.plots = false;
  const auto dir = scratch();
  const auto t = pp::derive(transferred, config, dir);

  // The direct run: the pitch about 7.5 D with the moments about 7.5 D.
  pp::DeriveInputs direct;
  direct.run = {"cg", mach, 0.0, x_cg, 0, 1000};
  direct.harmonic.push_back(harmonic(x_cg));
  const auto r = pp::derive(direct, config, dir);

  const double damping = find(r.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq);
  EXPECT_NEAR(find(t.rows, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cg_transfer, x_cg), damping,
              1e-6 * std::abs(damping));
  const double cm_alphadot_b = m.Cm_alphadot + d * m.CN_alphadot;
  EXPECT_NEAR(find(r.rows, pp::Quantity::Cm_alpha, pp::Method::harmonic_lsq) -
                  find(t.rows, pp::Quantity::Cm_alpha, pp::Method::cg_transfer, x_cg),
              2.0 * d * k * k * cm_alphadot_b, 1e-3);
  // The static rows of the steady run about 5.5 D, moved exactly: Cm_b = Cm_a + CN (x_b − x_a).
  const double cn = m.CN_alpha * 2.0 * synth::deg, cm_a = m.Cm_alpha * 2.0 * synth::deg;
  EXPECT_NEAR(find(t.rows, pp::Quantity::CN, pp::Method::static_run), cn, 1e-12);
  EXPECT_NEAR(find(t.rows, pp::Quantity::Cm, pp::Method::static_run), cm_a + cn * d, 1e-12);
  fs::remove_all(dir);
}
