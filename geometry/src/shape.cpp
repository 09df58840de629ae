// Analytic Basic Finner shape (see Shape in geometry.hpp for the construction).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry {

namespace {
double theta_of(const GeometryConfig& c) { return c.nose_half_angle_deg * std::numbers::pi / 180.0; }
}  // namespace

Shape::Shape(const GeometryConfig& c) : config(c) {}

double Shape::tip_center_x() const { return config.nose_tip_radius / std::sin(theta_of(config)); }

double Shape::nose_tip_x() const { return tip_center_x() - config.nose_tip_radius; }

double Shape::tip_tangent_x() const {
  return tip_center_x() - config.nose_tip_radius * std::sin(theta_of(config));
}

double Shape::tip_tangent_radius() const { return config.nose_tip_radius * std::cos(theta_of(config)); }

double Shape::nose_length() const { return config.body_radius() / std::tan(theta_of(config)); }

double Shape::body_radius_at(double x) const {
  if (x < nose_tip_x() || x > config.length) return 0.0;
  if (x < tip_tangent_x()) {
    const double r = config.nose_tip_radius, dx = x - tip_center_x();
    return std::sqrt(std::max(0.0, r * r - dx * dx));
  }
  if (x < nose_length()) return x * std::tan(theta_of(config));
  return config.body_radius();
}

double Shape::fin_wedge_half_angle() const {
  // A cos β − B sin β = r  ⇔  √(A²+B²) cos(β + δ) = r,  δ = atan2(B, A).
  const double a = 0.5 * config.fin_te_thickness;
  const double b = config.fin_chord - config.fin_le_radius;
  return std::acos(config.fin_le_radius / std::hypot(a, b)) - std::atan2(b, a);
}

double Shape::fin_le_center_x() const { return config.fin_le_x() + config.fin_le_radius; }

double Shape::fin_le_tangent_x() const {
  return fin_le_center_x() - config.fin_le_radius * std::sin(fin_wedge_half_angle());
}

double Shape::fin_half_thickness(double x) const {
  return 0.5 * config.fin_te_thickness - (config.fin_te_x() - x) * std::tan(fin_wedge_half_angle());
}

double Shape::fin_section_half_thickness(double x) const {
  if (x < config.fin_le_x() || x > config.fin_te_x()) return 0.0;
  if (x < fin_le_tangent_x()) {
    const double r = config.fin_le_radius, dx = x - fin_le_center_x();
    return std::sqrt(std::max(0.0, r * r - dx * dx));
  }
  return fin_half_thickness(x);
}

}  // namespace dynstab::geometry
