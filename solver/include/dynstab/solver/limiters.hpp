// TVD flux limiters ψ(r) of the face interpolation (paper Eqs. 2.11–2.12, Fig. 2.1).
//
// Face value on the owner (P) side, upwind P, linear interpolation weight w of P:
//   Ψ_f+ = Ψ_P + ψ(r)·(1 − w)·(Ψ_N − Ψ_P),   r = 2 d·(∇Ψ)_P / (Ψ_N − Ψ_P) − 1,   (2.11–2.12)
// d = C_N − C_P (OpenFOAM's limitedScheme / NVDTVD form). On a uniform 1-D mesh r is the
// classical ratio of successive gradients. ψ ≡ 1 is unlimited linear interpolation.
// Sweby's TVD region: ψ = 0 for r ≤ 0, 0 ≤ ψ ≤ min(2r, 2); ψ(1) = 1 for second order.
// The kernels evaluate ψ(r)·(Ψ_N − Ψ_P) as increment(rΔ, Δ), with no division by Δ.
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

namespace dynstab::solver {

enum class Limiter { minmod, van_leer, van_albada, superbee, none };

inline double limiter_minmod(double r) { return std::max(0.0, std::min(r, 1.0)); }
inline double limiter_van_leer(double r) { return (r + std::abs(r)) / (1.0 + std::abs(r)); }
inline double limiter_van_albada(double r) { return r > 0.0 ? r * (r + 1.0) / (r * r + 1.0) : 0.0; }
inline double limiter_superbee(double r) {
  return std::max({0.0, std::min(2.0 * r, 1.0), std::min(r, 2.0)});
}
inline double limiter_none(double) { return 1.0; }

/// Tag types for the templated face loops: the limiter is chosen once per residual.
/// increment(a, Δ) = ψ(a/Δ)·Δ with a = rΔ = 2d·∇Ψ − Δ, the same function of r written
/// without the division (0 when aΔ ≤ 0, which covers Δ = 0), as the kernels use it.
struct LimiterMinmod {
  static double psi(double r) { return limiter_minmod(r); }
  static double increment(double a, double d) {
    // minmod(a, d) without branches: (sign a + sign d)/2 · min(|a|, |d|).
    return (std::copysign(0.5, a) + std::copysign(0.5, d)) * std::min(std::abs(a), std::abs(d));
  }
};
struct LimiterVanLeer {
  static double psi(double r) { return limiter_van_leer(r); }
  static double increment(double a, double d) {
    const double ad = a * d;  // selects, not branches: the signs are unpredictable
    const double den = ad > 0.0 ? a + d : 1.0;
    return ad > 0.0 ? 2.0 * ad / den : 0.0;
  }
};
struct LimiterVanAlbada {
  static double psi(double r) { return limiter_van_albada(r); }
  static double increment(double a, double d) {
    const double ad = a * d;
    const double den = ad > 0.0 ? a * a + d * d : 1.0;
    return ad > 0.0 ? (a + d) * ad / den : 0.0;
  }
};
struct LimiterSuperbee {
  static double psi(double r) { return limiter_superbee(r); }
  static double increment(double a, double d) {
    const double aa = std::abs(a), ad = std::abs(d);
    const double m = std::max(std::min(2.0 * aa, ad), std::min(aa, 2.0 * ad));
    return (std::copysign(0.5, a) + std::copysign(0.5, d)) * m;
  }
};
struct LimiterNone {
  static double psi(double) { return 1.0; }
  static double increment(double, double d) { return d; }
};

/// Calls f(tag) with the tag type of `limiter`.
template <class F>
decltype(auto) dispatch_limiter(Limiter limiter, F&& f) {
  switch (limiter) {
    case Limiter::van_leer: return f(LimiterVanLeer{});
    case Limiter::van_albada: return f(LimiterVanAlbada{});
    case Limiter::superbee: return f(LimiterSuperbee{});
    case Limiter::none: return f(LimiterNone{});
    case Limiter::minmod: break;
  }
  return f(LimiterMinmod{});
}

/// ψ(r) of a limiter chosen at run time (tests and tools; kernels use the tags).
inline double limiter_value(Limiter limiter, double r) {
  return dispatch_limiter(limiter, [r](auto tag) { return decltype(tag)::psi(r); });
}

/// Eq. 2.12 with OpenFOAM's guard against a vanishing face difference: r for the side whose
/// cell gradient projected on d is `gradc_d`, with face difference `delta` = Ψ_N − Ψ_P.
inline double limiter_ratio(double gradc_d, double delta) {
  if (std::abs(gradc_d) >= 1000.0 * std::abs(delta))
    return 2.0 * 1000.0 * (gradc_d >= 0.0 ? 1.0 : -1.0) * (delta >= 0.0 ? 1.0 : -1.0) - 1.0;
  return 2.0 * (gradc_d / delta) - 1.0;
}

inline constexpr std::string_view limiter_names[] = {"minmod", "van_leer", "van_albada",
                                                     "superbee", "none"};
inline std::string_view limiter_name(Limiter l) { return limiter_names[static_cast<int>(l)]; }

}  // namespace dynstab::solver
