// Azimuthal lines θ_k(x, r) (see azimuthal.hpp).
#include "azimuthal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dynstab::mesher::detail {

namespace {
constexpr double pi = std::numbers::pi;
double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
}  // namespace

Azimuthal make_azimuthal(const geometry::Shape& shape, const MeshConfig& config, const Design& d, int level) {
  Azimuthal a;
  const int f = level + 1;
  a.shape = &shape;
  a.n_fins = shape.config.fin_count;
  if (a.n_fins == 0) {
    a.n_total = f * d.u_sector;
    return a;
  }
  a.n_gap = f * d.u_gap;
  a.n_sector = f * d.u_sector;
  a.n_per = a.n_gap + a.n_sector;
  a.n_total = a.n_fins * a.n_per;
  a.n_sector_design = d.n_sector_design;
  a.fin_surface_spacing = config.fin_surface_spacing;
  a.x_front = d.x_front;
  a.x_te = d.x_te;
  a.r_body = d.r_body;
  a.r_tip = d.r_tip;
  a.wedge_half_angle = shape.fin_wedge_half_angle();
  a.le_radius = shape.config.fin_le_radius;
  a.le_center_x = shape.fin_le_center_x();
  for (int k = 1; k <= a.n_fins; ++k) a.phi.push_back(shape.config.fin_roll_angle(k));
  const double b = a.wedge_half_angle;
  for (int l = 0; l <= a.n_gap; ++l) {
    const double w = -(0.5 * pi - b) + l * (pi - 2.0 * b) / a.n_gap;
    a.omega.push_back(w);
    a.s_gap.push_back(std::sin(w) / std::cos(b));
  }
  a.s_gap.front() = -1.0;
  a.s_gap.back() = 1.0;
  return a;
}

void Azimuthal::angles(double x, double r, double* theta) const {
  if (n_fins == 0) {
    for (int k = 0; k < n_total; ++k) theta[k] = 2.0 * pi * k / n_total;
    return;
  }
  const double dphi = 2.0 * pi / n_fins;
  const double xc = std::clamp(x, x_front, x_te), rc = std::clamp(r, r_body, r_tip);
  const double hb = h(xc);
  // 1. Blend weight: 0 in the fin box, 1 at blend_length from it and on the axis.
  const double dx = std::max({x_front - x, 0.0, x - x_te}), dr = std::max(r - r_tip, 0.0);
  const double bd = smoothstep(std::hypot(dx, dr) / blend_length);
  const double ba = r < r_body ? smoothstep((r_body - r) / r_body) : 0.0;
  const double bw = 1.0 - (1.0 - bd) * (1.0 - ba);
  // 2. Gap lines relative to the fin.
  std::vector<double> rel(static_cast<std::size_t>(n_per));
  for (int l = 0; l <= n_gap && l < n_per; ++l)
    rel[static_cast<std::size_t>(l)] = (1.0 - bw) * std::asin(s_gap[static_cast<std::size_t>(l)] * hb / rc) +
                                       bw * (l - 0.5 * n_gap) * dphi / n_per;
  // 3. Sector lines from this fin's upper face to the next fin's lower face.
  const double alpha = (1.0 - bw) * std::asin(hb / rc) + bw * 0.5 * n_gap * dphi / n_per;
  const double width = dphi - 2.0 * alpha;
  const double spacing = fin_surface_spacing / (rc * width);
  const bool cluster = spacing * n_sector_design < 1.0;
  const Distribution vin = cluster ? make_vinokur(1.0, n_sector_design, spacing, spacing) : make_uniform(1.0);
  for (int l = n_gap + 1; l < n_per; ++l) {
    const double t = static_cast<double>(l - n_gap) / n_sector;
    rel[static_cast<std::size_t>(l)] = alpha + width * ((1.0 - bw) * vin(t) + bw * t);
  }
  for (int m = 0; m < n_fins; ++m)
    for (int l = 0; l < n_per; ++l) theta[m * n_per + l] = phi[static_cast<std::size_t>(m)] + rel[static_cast<std::size_t>(l)];
}

int Azimuthal::gap_fin(int k, int& l) const {
  if (n_fins == 0) return -1;
  k = ((k % n_total) + n_total) % n_total;
  l = k % n_per;
  if (l == 0 || l <= n_gap) return k / n_per;
  return -1;
}

bool Azimuthal::cell_in_gap(int k, int& fin) const {
  if (n_fins == 0) return false;
  k = ((k % n_total) + n_total) % n_total;
  fin = k / n_per;
  return k % n_per < n_gap;
}

double Azimuthal::max_sector_growth() const {
  if (n_fins == 0) return 1.0;
  const double dphi = 2.0 * pi / n_fins;
  double worst = 1.0;
  for (double r : {r_body, r_tip})
    for (double x : {x_front, x_te}) {
      const double width = r * (dphi - 2.0 * std::asin(h(x) / r));
      const double rel = fin_surface_spacing / width;
      if (rel * n_sector_design >= 1.0) continue;
      worst = std::max(worst, max_ratio(make_vinokur(1.0, n_sector_design, rel, rel).sample(n_sector)));
    }
  return worst;
}

}  // namespace dynstab::mesher::detail
