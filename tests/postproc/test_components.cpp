// Per-component contributions (paper Fig. 4.20) and the table rows of a run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "dynstab/load_history.hpp"
#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> families = {"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"};

/// A linear model per patch about the CG 5.5 D: the fins carry most of the damping, the
/// horizontal pair (fin2, fin4 in "+") more normal force than the vertical pair.
std::map<std::string, synth::LinearModel> patch_models() {
  std::map<std::string, synth::LinearModel> m;
  auto model = [](double cn_a, double cn_q, double cm_a, double cm_q, double cm_ad) {
    synth::LinearModel l;
    l.x_ref = 5.5;
    l.CA0 = 0.05;
    l.CN_alpha = cn_a;
    l.CN_q = cn_q;
    l.Cm_alpha = cm_a;
    l.Cm_q = cm_q;
    l.Cm_alphadot = cm_ad;
    return l;
  };
  m["nose"] = model(2.1, 4.0, 9.0, -10.0, -2.0);
  m["body"] = model(1.2, 3.0, 1.5, -6.0, -1.0);
  m["base"] = model(0.0, 0.0, 0.0, 0.0, 0.0);
  m["fin1"] = model(0.4, 6.0, -1.4, -20.0, -3.0);
  m["fin3"] = model(0.4, 6.0, -1.4, -20.0, -3.0);
  m["fin2"] = model(3.9, 40.0, -14.5, -140.0, -25.0);
  m["fin4"] = model(3.9, 40.0, -14.5, -140.0, -25.0);
  return m;
}

/// One history holding every patch's loads and their sum as the total.
pp::LoadHistory combined(const std::function<pp::LoadHistory(const synth::LinearModel&)>& run) {
  const auto models = patch_models();
  pp::LoadHistory out;
  for (const auto& f : families) {
    const auto part = run(models.at(f));
    if (out.names.empty()) {
      out = dynstab::io::make_load_history(families, part.n_rows());
      for (const char* k : {"step", "time", "alpha_deg", "phi_deg", "p_star", "q_star"}) out.column(k) = part.column(k);
    }
    for (auto c : dynstab::loads::coefficient_names) {
      out.column(dynstab::loads::patch_column(f, c)) = part.column(c);
      auto& total = out.column(c);
      for (std::size_t r = 0; r < total.size(); ++r) total[r] += part.column(c)[r];
    }
  }
  return out;
}

double value_of(const std::vector<pp::ComponentValue>& v, const std::string& component, pp::Quantity q, pp::Method m) {
  for (const auto& x : v) {
    if (x.component == component && x.quantity == q && x.method == m) return x.value;
  }
  ADD_FAILURE() << "no " << component << " " << pp::to_string(q) << " " << pp::to_string(m);
  return NAN;
}

}  // namespace

TEST(Components, HarmonicSharesAreRecoveredAndSumToTheTotal) {
  pp::HarmonicMotion h;
  h.amplitude_deg = 1.0;
  h.reduced_frequency = 0.1;
  h.mach = 1.89;
  const auto hist = combined([&](const synth::LinearModel& m) {
    return synth::pitch_history(m, synth::harmonic_pitch(5.5, h.mach, 0.0, 1.0, 0.1), h.period() / 900.1, 3 * 901);
  });
  const auto groups = pp::default_components(families);
  const auto v = pp::harmonic_components(hist, groups, h);
  const auto models = patch_models();
  auto damping = [&](std::initializer_list<const char*> fs) {
    double s = 0.0;
    for (const char* f : fs) s += models.at(f).Cm_q + models.at(f).Cm_alphadot;
    return s;
  };
  for (auto method : {pp::Method::harmonic_lsq, pp::Method::harmonic_fourier}) {
    const double fins = value_of(v, "fins", pp::Quantity::Cmq_plus_Cmalphadot, method);
    const double nose_body = value_of(v, "nose_body", pp::Quantity::Cmq_plus_Cmalphadot, method);
    const double base = value_of(v, "base", pp::Quantity::Cmq_plus_Cmalphadot, method);
    const double total = value_of(v, "total", pp::Quantity::Cmq_plus_Cmalphadot, method);
    EXPECT_NEAR(fins, damping({"fin1", "fin2", "fin3", "fin4"}), 1e-6 * 400);
    EXPECT_NEAR(nose_body, damping({"nose", "body"}), 1e-6 * 400);
    EXPECT_NEAR(fins + nose_body + base, total, 1e-9 * std::abs(total));
    for (auto q : {pp::Quantity::Cm_alpha, pp::Quantity::CN_alpha}) {
      const double sum = value_of(v, "fins", q, method) + value_of(v, "nose_body", q, method) +
                         value_of(v, "base", q, method);
      EXPECT_NEAR(sum, value_of(v, "total", q, method), 1e-9 * std::abs(sum));
    }
  }
  const auto csv = pp::format_components_csv({"c", 1.89, 0.0, 5.5}, v);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "case,mach,alpha_deg,cg_xD,component,quantity,method,value");
  EXPECT_NE(csv.find("c,1.89,0,5.5,fins,Cmq_plus_Cmalphadot,harmonic_lsq,"), std::string::npos);
}

TEST(Components, CprmAndCrrmSharesSumToTheTotal) {
  const auto groups = pp::default_components(families);
  auto cprm = [&](double q) {
    return combined([&](const synth::LinearModel& m) {
      const double duration = 2.0 * synth::deg / (2.0 * 1.89 * std::abs(q));
      return synth::pitch_history(m, synth::constant_pitch(5.5, 1.89, 2.0, q), duration / 1000, 1000);
    });
  };
  const auto v = pp::cprm_components(cprm(-0.002), cprm(-0.003), groups, 0.5);
  const double total = value_of(v, "total", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cprm);
  const double sum = value_of(v, "fins", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cprm) +
                     value_of(v, "nose_body", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cprm) +
                     value_of(v, "base", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cprm);
  EXPECT_NEAR(sum, total, 1e-9 * std::abs(total));
  EXPECT_NEAR(total, -395.0, 1e-6 * 395.0);  // Σ (Cmq + Cmα̇) of patch_models()

  // Roll: each fin damps, the body does not.
  auto roll = dynstab::io::make_load_history(families, 2001);
  for (std::size_t r = 0; r < roll.n_rows(); ++r) {
    const double t = 0.05 * r, p_star = 0.01;
    roll.column("time")[r] = t;
    roll.column("phi_deg")[r] = 2.0 * 1.89 * p_star * t / synth::deg;
    roll.column("p_star")[r] = p_star;
    for (const char* f : {"fin1", "fin2", "fin3", "fin4"}) roll.column(std::string(f) + ".Cl")[r] = -5.6 * p_star;
    roll.column("Cl")[r] = 4 * -5.6 * p_star;
  }
  pp::RollOptions o;
  o.window = pp::RollWindow::after_angle;
  o.skip_deg = 5.0;
  const auto w = pp::crrm_components(roll, nullptr, groups, o);
  EXPECT_NEAR(value_of(w, "fins", pp::Quantity::Clp, pp::Method::crrm), -22.4, 1e-9);
  EXPECT_NEAR(value_of(w, "nose_body", pp::Quantity::Clp, pp::Method::crrm), 0.0, 1e-12);
  EXPECT_NEAR(value_of(w, "total", pp::Quantity::Clp, pp::Method::crrm), -22.4, 1e-9);
}

TEST(Components, HarmonicRowsCarryTheRunAndBothMethods) {
  pp::HarmonicMotion h;
  h.mach = 1.89;
  synth::LinearModel m;
  m.Cm_q = -378.0;
  m.CN_q = 90.0;
  m.CN_alphadot = 30.0;
  const auto hist = synth::pitch_history(m, synth::harmonic_pitch(5.5, 1.89, 0.0, 1.0, 0.1), h.period() / 500.0, 1501);
  const auto cm = pp::fit_harmonic(hist, "Cm", h);
  const auto cn = pp::fit_harmonic(hist, "CN", h);
  const pp::RunInfo run{"quickstart", 1.89, 0.0, 5.5, 1, 300000, 42.0};
  const auto rows = pp::harmonic_rows(run, cm, cn);
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.case_name, "quickstart");
    EXPECT_EQ(r.cells, 300000);
    EXPECT_EQ(r.wall_s, 42.0);
    if (r.quantity == pp::Quantity::Cmq_plus_Cmalphadot) {
      EXPECT_NEAR(r.value, -378.0, 1e-3);
    }
    if (r.quantity == pp::Quantity::CN_alpha) {
      EXPECT_NEAR(r.value, m.CN_alpha, 1e-6);
    }
    // The normal-force damping of the model, CNq + CNα̇ = 120 (Eq. 3.8 on CN), to the
    // accuracy of the damping sum above (1e-3 of 378).
    if (r.quantity == pp::Quantity::CNq_plus_CNalphadot) {
      EXPECT_NEAR(r.value, m.CN_q + m.CN_alphadot, 1e-3);
    }
  }
  EXPECT_EQ(rows[0].method, pp::Method::harmonic_lsq);
  EXPECT_EQ(rows[3].quantity, pp::Quantity::CNq_plus_CNalphadot);
  EXPECT_EQ(rows[3].value, cn.all.lsq.damping);  // the fit's value, not another computation
  EXPECT_EQ(rows[7].method, pp::Method::harmonic_fourier);
  EXPECT_EQ(rows[7].value, cn.all.fourier.damping);
}

// The fins' and body's shares of a pitch run about another CG, moved by the rigid transfer
// (derive's cg_transfer rows, Fig. 4.20 at every CG of a sweep by transfer), against the
// shares of the direct run about that CG: the damping sums agree exactly in the linear model
// (each group's loads transfer as the total's), and the groups still sum to the total.
TEST(Components, TransferredSharesMatchThoseOfADirectRunAboutTheOtherCg) {
  const double mach = 2.49, k = 0.1, x_run = 5.5, x_cg = 7.5;
  auto run_about = [&](double pivot) {
    pp::HarmonicInput h;
    h.name = "harmonic_pitch";
    h.motion = {0.0, 1.0, k, mach, 0.0};
    h.history = combined([&](const synth::LinearModel& m) {
      return synth::pitch_history(m, synth::harmonic_pitch(pivot, mach, 0.0, 1.0, k), h.motion.period() / 400.0, 1201);
    });
    return h;
  };
  pp::DeriveConfig config;
  config.plots = false;
  const fs::path dir = fs::temp_directory_path() / "dynstab_components_transfer";
  pp::DeriveInputs moved;
  moved.run = {"cg", mach, 0.0, x_cg, 0, 1000};
  moved.transfer_harmonic.push_back(run_about(x_run));
  moved.transfer_from_cg = x_run;
  const auto t = pp::derive(moved, config, dir);
  pp::DeriveInputs direct;
  direct.run = {"cg", mach, 0.0, x_cg, 0, 1000};
  direct.harmonic.push_back(run_about(x_cg));
  const auto r = pp::derive(direct, config, dir);
  double sum = 0.0;
  for (const char* g : {"fins", "nose_body", "base"}) {
    const double transferred = value_of(t.components, g, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cg_transfer);
    const double there = value_of(r.components, g, pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq);
    EXPECT_NEAR(transferred, there, 1e-6 * std::max(1.0, std::abs(there))) << g;
    sum += transferred;
  }
  double total = 0.0;
  for (const auto& row : t.rows)
    if (row.quantity == pp::Quantity::Cmq_plus_Cmalphadot && row.method == pp::Method::cg_transfer) total = row.value;
  EXPECT_NEAR(sum, total, 1e-9 * std::abs(total));
  // The fins' share shrinks as the CG moves towards them (their moment arm shortens).
  pp::DeriveInputs at_run;
  at_run.run = {"cg", mach, 0.0, x_run, 0, 1000};
  at_run.harmonic.push_back(run_about(x_run));
  const double fins_at_run =
      value_of(pp::derive(at_run, config, dir).components, "fins", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::harmonic_lsq);
  EXPECT_LT(std::abs(value_of(t.components, "fins", pp::Quantity::Cmq_plus_Cmalphadot, pp::Method::cg_transfer)),
            0.9 * std::abs(fins_at_run));
  fs::remove_all(dir);
}
