// Independent closed forms and quadratures for the Basic Finner's volume and areas, written
// from the construction in geometry.hpp (not calling Shape), for the geometry tests.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry::test {

inline double simpson(const std::function<double(double)>& f, double a, double b, int n = 2000) {
  if (b <= a) return 0.0;
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

/// Body of revolution: spherical cap + cone frustum + cylinder (lengths in D, R = 1/2).
struct BodyFormulas {
  double x_tip, x_tangent, r_tangent, nose_length, volume, nose_area, cylinder_area, base_area;

  explicit BodyFormulas(const GeometryConfig& c) {
    const double pi = std::numbers::pi, R = 0.5, rn = c.nose_tip_radius;
    const double th = c.nose_half_angle_deg * pi / 180;
    // Sphere centred at rn/sin θ on the axis, inscribed in the cone from the apex x = 0.
    const double xc = rn / std::sin(th);
    x_tip = xc - rn;
    x_tangent = xc - rn * std::sin(th);
    r_tangent = rn * std::cos(th);
    nose_length = R / std::tan(th);
    const double h_cap = x_tangent - x_tip;  // = rn (1 − sin θ)
    const double v_cap = pi * h_cap * h_cap * (3 * rn - h_cap) / 3;
    const double v_frustum = pi / 3 * (nose_length - x_tangent) * (r_tangent * r_tangent + r_tangent * R + R * R);
    const double v_cyl = pi * R * R * (c.length - nose_length);
    volume = v_cap + v_frustum + v_cyl;
    nose_area = 2 * pi * rn * h_cap + pi * (r_tangent + R) * (nose_length - x_tangent) / std::cos(th);
    cylinder_area = 2 * pi * R * (c.length - nose_length);
    base_area = pi * R * R;
  }
};

/// One fin outside the cylinder r = R: section from the tangency construction, volume and
/// the areas of its faces, and the cylinder area it covers.
struct FinFormulas {
  double beta, x_tangent, section_area, volume, area, footprint;

  explicit FinFormulas(const GeometryConfig& c) {
    const double R = 0.5, r = c.fin_le_radius, t2 = c.fin_te_thickness / 2, chord = c.fin_chord;
    const double x_te = c.fin_te_x(), x_le = x_te - chord, xc = x_le + r, z_tip = R + c.fin_span;
    // Wedge half-angle: the face through (x_te, t/2) at distance r from (xc, 0):
    // (t/2) cos β − (chord − r) sin β = r, solved by bisection.
    double lo = 0, hi = std::numbers::pi / 2;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((t2 * std::cos(mid) - (chord - r) * std::sin(mid) - r) > 0 ? lo : hi) = mid;
    }
    beta = 0.5 * (lo + hi);
    x_tangent = xc - r * std::sin(beta);
    const double phi_s = std::numbers::pi / 2 - beta;  // half-angle of the leading-edge arc
    auto h_wedge = [&](double x) { return t2 - (x_te - x) * std::tan(beta); };
    // ∫_{−h}^{h} √(R² − η²) dη
    auto G = [&](double h) { return h * std::sqrt(R * R - h * h) + R * R * std::asin(h / R); };
    const double a_circle = r * r * (phi_s - std::sin(phi_s) * std::cos(phi_s));
    const double a_wedge = (x_te - x_tangent) * (h_wedge(x_tangent) + t2);
    section_area = a_circle + a_wedge;
    // Leading-edge region in the angle α from the front: x = xc − r cos α, h = r sin α.
    auto in_circle = [&](const std::function<double(double)>& f_of_h) {
      return simpson([&](double a) { return f_of_h(r * std::sin(a)) * r * std::sin(a); }, 0, phi_s);
    };
    auto in_wedge = [&](const std::function<double(double)>& f_of_h) {
      return simpson([&](double x) { return f_of_h(h_wedge(x)); }, x_tangent, x_te);
    };
    auto G_of = [&](double h) { return G(h); };
    volume = section_area * z_tip - in_circle(G_of) - in_wedge(G_of);
    auto cover = [&](double h) { return 2 * R * std::asin(h / R); };
    footprint = in_circle(cover) + in_wedge(cover);
    auto span_at = [&](double eta) { return z_tip - std::sqrt(R * R - eta * eta); };
    const double wedge_faces =
        2 * simpson([&](double x) { return span_at(h_wedge(x)); }, x_tangent, x_te) / std::cos(beta);
    const double le_face = simpson([&](double a) { return span_at(r * std::sin(a)) * r; }, -phi_s, phi_s);
    const double te_face = 2 * t2 * z_tip - G(t2);
    area = wedge_faces + le_face + te_face + section_area;
  }
};

}  // namespace dynstab::geometry::test
