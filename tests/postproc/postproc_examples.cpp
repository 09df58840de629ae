// Writes the post-processing plots for synthetic load histories (a linear model with the
// Table IX values at M 1.832 plus noise and a start-up transient) into a folder, to show
// what `dynstab derive` draws: postproc_examples <folder>. Not a test; docs/postproc.md
// shows its output.
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: postproc_examples <folder>\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    synth::LinearModel m;
    m.x_ref = 5.5;
    m.CN_alpha = 11.78;
    m.CN_q = 90.0;
    m.CN_alphadot = 30.0;
    m.Cm_alpha = -28.0;
    m.Cm_q = -300.0;
    m.Cm_alphadot = -78.0;

    // Harmonic pitch, k = 0.1, αA = 1°, M 1.89 (paper §4.3), 3 periods, transient in period 1.
    pp::HarmonicMotion h;
    h.amplitude_deg = 1.0;
    h.reduced_frequency = 0.1;
    h.mach = 1.89;
    auto hist = synth::pitch_history(m, synth::harmonic_pitch(5.5, 1.89, 0.0, 1.0, 0.1), h.period() / 600.0, 1800);
    const auto& t = hist.column("time");
    auto& cm = hist.column("Cm");
    for (std::size_t i = 0; i < t.size(); ++i) cm[i] += 0.15 * std::exp(-t[i] / 3.0);
    synth::add_noise(hist, "Cm", 0.004, 7u);
    const auto refs = pp::builtin_references();
    const auto fit = pp::fit_harmonic(hist, "Cm", h);
    // The loop's reference slope: the Cm_alpha the table would cite beside this run's.
    const auto cm_alpha = pp::make_row({"example", 1.89, 0.0, 5.5}, pp::Quantity::Cm_alpha, pp::Method::harmonic_lsq,
                                       fit.all.lsq.static_derivative);
    pp::plot_hysteresis(dir / "example_hysteresis_Cm", hist, "Cm", h, {}, true, pp::nearest_reference(cm_alpha, refs));
    std::printf("harmonic: Cmq+Cmalphadot LSQ %.2f Fourier %.2f (model %.2f), per period:", fit.all.lsq.damping,
                fit.all.fourier.damping, m.Cm_q + m.Cm_alphadot);
    for (const auto& p : fit.periods) std::printf(" %.2f/%.2f", p.lsq.damping, p.fourier.damping);
    std::printf("\n");

    // CPRM 2° → 0° at q* = −0.002, −0.003 (Table 4.8) with a start-up transient.
    std::vector<pp::LoadHistory> runs;
    for (double q : {-0.002, -0.003}) {
      const double duration = 2.0 * synth::deg / (2.0 * 1.89 * std::abs(q));
      auto r = synth::pitch_history(m, synth::constant_pitch(5.5, 1.89, 2.0, q), duration / 800, 800);
      const auto& tr = r.column("time");
      auto& c = r.column("Cm");
      for (std::size_t i = 0; i < tr.size(); ++i) c[i] += 0.3 * q / 0.002 * std::exp(-tr[i] / (0.1 * duration));
      runs.push_back(std::move(r));
    }
    pp::plot_cprm(dir / "example_cprm_Cm", runs, "Cm", 0.5);

    // CRRM through one revolution at p* = 0.005, 0.01 (Eq. 3.16) with Clp = −22.4, a
    // start-up transient and the four fins' passage ripple.
    std::vector<pp::LoadHistory> rolls;
    for (double p : {0.005, 0.01}) {
      auto r = dynstab::io::make_load_history({}, 721);
      const double duration = 360.0 * synth::deg / (2.0 * 1.89 * p);
      for (std::size_t i = 0; i < r.n_rows(); ++i) {
        const double phi = 0.5 * static_cast<double>(i);
        r.column("time")[i] = duration * phi / 360.0;
        r.column("phi_deg")[i] = phi;
        r.column("p_star")[i] = p;
        r.column("Cl")[i] = -22.4 * p + 0.004 * p / 0.01 * std::sin(4.0 * phi * synth::deg) +
                            0.05 * p / 0.01 * std::exp(-phi / 20.0);
      }
      rolls.push_back(std::move(r));
    }
    pp::plot_crrm(dir / "example_crrm_Cl", rolls, "Cl", pp::RollOptions{pp::RollWindow::fin_passages, 4, 1, 0.0});

    // Derivative against Mach with the references: a made-up dynstab series.
    std::vector<pp::DerivativeRow> rows;
    const double machs[] = {1.5, 1.89, 2.5, 3.0};
    const double values[] = {-420.0, -370.0, -320.0, -290.0};
    for (int i = 0; i < 4; ++i) {
      rows.push_back(pp::make_row({"example", machs[i], 0.0, 5.5}, pp::Quantity::Cmq_plus_Cmalphadot,
                                  pp::Method::harmonic_lsq, values[i]));
    }
    pp::plot_vs_mach(dir / "example_damping_vs_mach", rows, pp::Quantity::Cmq_plus_Cmalphadot, refs);
    // The derive stage on the harmonic run split into patches (fins 85 % of the damping
    // about 5.5 D), moved to the CG stations of paper Table 4.13.
    pp::HarmonicInput hi{"harmonic", {}, h, std::numeric_limits<double>::quiet_NaN()};
    hi.history = dynstab::io::make_load_history({"nose", "body", "base", "fin1", "fin2", "fin3", "fin4"}, hist.n_rows());
    for (std::size_t c = 0; c < 13; ++c) hi.history.values[c] = hist.values[c];
    synth::LinearModel fin = m, front = m;  // fins: normal force at 9.5 D; the rest at 2 D
    fin.CN_alpha = 8.5;
    fin.Cm_alpha = -8.5 * 4.0;
    fin.CN_q = 8.5 * 2 * 4.0;
    fin.CN_alphadot = 0.0;
    fin.Cm_q = -8.5 * 2 * 16.0;
    fin.Cm_alphadot = 0.0;
    front.CN_alpha = m.CN_alpha - fin.CN_alpha;
    front.Cm_alpha = front.CN_alpha * 3.5;
    front.CN_q = front.CN_alpha * 2 * -3.5;
    front.Cm_q = front.CN_alpha * 2 * -12.25;
    front.CN_alphadot = front.Cm_alphadot = 0.0;
    const auto hf = synth::pitch_history(fin, synth::harmonic_pitch(5.5, 1.89, 0.0, 1.0, 0.1), h.period() / 600.0, 1800);
    const auto hn = synth::pitch_history(front, synth::harmonic_pitch(5.5, 1.89, 0.0, 1.0, 0.1), h.period() / 600.0, 1800);
    for (const char* c : {"CA", "CY", "CN", "Cl", "Cm", "Cn"}) {
      auto& total = hi.history.column(c);
      for (std::size_t r = 0; r < total.size(); ++r) {
        for (int f = 1; f <= 4; ++f) hi.history.column("fin" + std::to_string(f) + "." + c)[r] = hf.column(c)[r] / 4;
        hi.history.column(std::string("nose.") + c)[r] = 0.8 * hn.column(c)[r];
        hi.history.column(std::string("body.") + c)[r] = 0.2 * hn.column(c)[r];
        total[r] = hf.column(c)[r] + hn.column(c)[r];
      }
    }
    pp::DeriveInputs in;
    in.run = {"example", 1.89, 0.0, 5.5};
    in.harmonic.push_back(hi);
    pp::DeriveConfig config;
    config.cg_stations = {5.0, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5};
    const auto dd = dir / "derive";
    const auto res = pp::derive(in, config, dd);
    std::fputs(pp::format_derivatives_text(res.rows).c_str(), stdout);
    std::printf("wrote %s\n", dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "postproc_examples: %s\n", e.what());
    return 1;
  }
  return 0;
}
