// The load history file (forces.csv) the solver writes and post-processing reads.
//
// One row per time step (step 0 is the initial state, t = k·Δt), comma separated, with a
// header line. Columns, in this order:
//   step, time, alpha_deg, phi_deg, p_star, q_star, r_star,
//   CA, CY, CN, Cl, Cm, Cn,                    (total, body axes about the CG)
//   then for each wall patch <family> in mesh order:
//   <family>.CA, <family>.CY, <family>.CN, <family>.Cl, <family>.Cm, <family>.Cn
// time is non-dimensional, t·c∞/D, non-decreasing (0 on every row of a steady history
// converged with local time steps, which has no physical time) (the solver's unit: ρ∞ = 1, c∞ = 1, lengths in D);
// alpha_deg and phi_deg are the body's attitude (angle of attack, roll angle) at that
// step; p_star, q_star, r_star the rates made non-dimensional with D/(2V) (paper
// Eqs. 3.11, 3.15). Coefficients: reference area πD²/4, length D, conventions in README.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace dynstab::loads {

inline constexpr const char* history_file = "forces.csv";

inline constexpr std::array<std::string_view, 7> kinematic_columns = {
    "step", "time", "alpha_deg", "phi_deg", "p_star", "q_star", "r_star"};
inline constexpr std::array<std::string_view, 6> coefficient_names = {"CA", "CY", "CN",
                                                                      "Cl", "Cm", "Cn"};

/// "<family>.<coefficient>", e.g. "fin1.Cl".
inline std::string patch_column(std::string_view family, std::string_view coefficient) {
  return std::string(family) + "." + std::string(coefficient);
}

}  // namespace dynstab::loads
