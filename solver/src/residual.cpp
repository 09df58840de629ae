// The spatial residual (see dynstab/solver/residual.hpp for the recipe and equations).
#include "dynstab/solver/residual.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

namespace dynstab::solver {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }

}  // namespace

BoundaryCondition boundary_condition_of(mesh::PatchKind kind) {
  switch (kind) {
    case mesh::PatchKind::farfield: return BoundaryCondition::farfield;
    case mesh::PatchKind::outlet: return BoundaryCondition::outlet;
    case mesh::PatchKind::wall: break;
  }
  return BoundaryCondition::slip_wall;
}

Residual::Residual(const FvMesh& mesh, const FreeStream& free_stream, Scheme scheme,
                   std::vector<BoundaryCondition> patch_bc)
    : mesh_(mesh), free_stream_(free_stream), scheme_(scheme), patch_bc_(std::move(patch_bc)) {
  if (patch_bc_.empty())
    for (const FvPatch& p : mesh_.patches) patch_bc_.push_back(boundary_condition_of(p.kind));
  if (patch_bc_.size() != mesh_.patches.size())
    throw InputError("solver: " + std::to_string(patch_bc_.size()) + " boundary conditions given for " +
                     std::to_string(mesh_.patches.size()) + " patches");
  prim_.assign(sz(mesh_.n_cells) * n_prim, 0.0);
  for (index_t c = 0; c < mesh_.n_cells; ++c) {
    double* q = &prim_[sz(c) * n_prim];
    q[5] = mesh_.cx[sz(c)], q[6] = mesh_.cy[sz(c)], q[7] = mesh_.cz[sz(c)];
  }
  grad_.assign(sz(mesh_.n_cells) * n_grad, 0.0f);
  bstate_.assign(sz(mesh_.n_boundary_faces()) * 5, 0.0);
  flux_.assign(sz(mesh_.n_faces) * n_flux, 0.0);
  wave_.assign(sz(mesh_.n_faces), 0.0f);
  wave_sum_.assign(sz(mesh_.n_cells), 0.0);
}

std::size_t Residual::memory_bytes() const {
  return (prim_.capacity() + bstate_.capacity() + flux_.capacity() + wave_sum_.capacity()) * sizeof(double) +
         (grad_.capacity() + wave_.capacity()) * sizeof(float);
}

Primitive Residual::boundary_state(index_t b) const {
  const double* q = &bstate_[sz(b) * 5];
  const double g = free_stream_.gas.gamma;
  return {q[0], q[1], q[2], q[3], q[0] * q[4] / g};
}

// 1. Primitives: ρ, U in body axes, T = γp/ρ. Stops at the first bad cell (lowest index).
void Residual::primitives(const State& u, const Eigen::Matrix3d& rt) {
  const double g = free_stream_.gas.gamma;
  const double r00 = rt(0, 0), r01 = rt(0, 1), r02 = rt(0, 2), r10 = rt(1, 0), r11 = rt(1, 1),
               r12 = rt(1, 2), r20 = rt(2, 0), r21 = rt(2, 1), r22 = rt(2, 2);
  const double* rho = u.rho.data();
  const double* mx = u.mx.data();
  const double* my = u.my.data();
  const double* mz = u.mz.data();
  const double* e = u.energy.data();
  double* cell = prim_.data();
  const double bad = parallel_min(mesh_.n_cells, [&](index_t c) {
    const std::size_t i = sz(c);
    const double r = rho[i], inv = 1.0 / r;
    const double ux = mx[i] * inv, uy = my[i] * inv, uz = mz[i] * inv;
    const double p = (g - 1.0) * (e[i] - 0.5 * r * (ux * ux + uy * uy + uz * uz));
    double* q = cell + i * n_prim;
    q[0] = r;
    q[1] = r00 * ux + r01 * uy + r02 * uz;
    q[2] = r10 * ux + r11 * uy + r12 * uz;
    q[3] = r20 * ux + r21 * uy + r22 * uz;
    q[4] = g * p * inv;
    return (r > 0.0 && p > 0.0) ? std::numeric_limits<double>::infinity() : static_cast<double>(c);
  });
  if (bad < std::numeric_limits<double>::infinity()) {
    const index_t c = static_cast<index_t>(bad);
    const std::size_t i = sz(c);
    const double r = rho[i];
    const double p = (g - 1.0) * (e[i] - 0.5 * (mx[i] * mx[i] + my[i] * my[i] + mz[i] * mz[i]) / r);
    const index_t orig = mesh_.cell_from_mesh[i];
    throw BadStateError("bad state in cell " + std::to_string(orig) + " at (" + std::to_string(mesh_.cx[i]) +
                            ", " + std::to_string(mesh_.cy[i]) + ", " + std::to_string(mesh_.cz[i]) +
                            "): density " + std::to_string(r) + ", pressure " + std::to_string(p),
                        orig, r, p);
  }
}

// 2. Boundary face states by each patch's condition (body axes).
void Residual::boundary_states(const Primitive& inf, const Eigen::Vector3d& vo, const Eigen::Vector3d& om,
                               bool moving) {
  const double g = free_stream_.gas.gamma;
  const index_t ni = mesh_.n_interior_faces;
  for (std::size_t p = 0; p < mesh_.patches.size(); ++p) {
    const FvPatch& patch = mesh_.patches[p];
    const BoundaryCondition bc = patch_bc_[p];
    parallel_for(patch.n_faces(), [&](index_t k) {
      const std::size_t f = sz(patch.begin + k);
      const double sxf = mesh_.sx[f], syf = mesh_.sy[f], szf = mesh_.sz[f];
      const double mag = std::sqrt(sxf * sxf + syf * syf + szf * szf);
      const Vec3 n(sxf / mag, syf / mag, szf / mag);
      const double vs =
          moving ? (vo.x() * sxf + vo.y() * syf + vo.z() * szf + om.x() * mesh_.gx[f] + om.y() * mesh_.gy[f] +
                    om.z() * mesh_.gz[f]) / mag
                 : 0.0;
      const double* q = &prim_[sz(mesh_.owner[f]) * n_prim];
      const Primitive in{q[0], q[1], q[2], q[3], q[0] * q[4] / g};
      Primitive b;
      switch (bc) {
        case BoundaryCondition::slip_wall: b = bc_slip_wall(in, n, vs); break;
        case BoundaryCondition::farfield: b = bc_farfield(in, inf, n, vs, g); break;
        case BoundaryCondition::outlet: b = bc_outlet(in, inf, n, vs, g); break;
      }
      double* o = &bstate_[(f - sz(ni)) * 5];
      o[0] = b.rho, o[1] = b.u, o[2] = b.v, o[3] = b.w, o[4] = g * b.p / b.rho;
    });
  }
}

// 3. Gauss gradients with linear interpolation (Eq. 2.5), written as Σ_f (Ψ_f − Ψ_P) S_f / V
//    (equal for a closed cell, and exactly zero for a uniform field).
void Residual::gradients() {
  const index_t ni = mesh_.n_interior_faces;
  const index_t* off = mesh_.cell_face_offsets.data();
  const index_t* cf = mesh_.cell_faces.data();
  const index_t* own = mesh_.owner.data();
  const index_t* nei = mesh_.neighbour.data();
  const double* w = mesh_.weight.data();
  const double *sx = mesh_.sx.data(), *sy = mesh_.sy.data(), *szv = mesh_.sz.data();
  const double* cell = prim_.data();
  float* grad = grad_.data();
  const double* bs = bstate_.data();
  parallel_for(mesh_.n_cells, [&](index_t c) {
    const double* q = cell + sz(c) * n_prim;
    double g[15] = {};
    for (index_t e = off[c]; e < off[c + 1]; ++e) {
      const index_t ef = cf[e];
      double dq[5];
      double sgn;
      std::size_t f;
      if (ef >= 0) {
        f = sz(ef);
        sgn = 1.0;
        if (ef < ni) {  // owner side: Ψ_f − Ψ_P = (1 − w)(Ψ_N − Ψ_P)
          const double* qn = cell + sz(nei[f]) * n_prim;
          const double a = 1.0 - w[f];
          for (int k = 0; k < 5; ++k) dq[k] = a * (qn[k] - q[k]);
        } else {
          const double* qb = bs + (f - sz(ni)) * 5;
          for (int k = 0; k < 5; ++k) dq[k] = qb[k] - q[k];
        }
      } else {  // neighbour side: Ψ_f − Ψ_N = w (Ψ_P − Ψ_N)
        f = sz(~ef);
        sgn = -1.0;
        const double* qo = cell + sz(own[f]) * n_prim;
        const double a = w[f];
        for (int k = 0; k < 5; ++k) dq[k] = a * (qo[k] - q[k]);
      }
      const double ax = sgn * sx[f], ay = sgn * sy[f], az = sgn * szv[f];
      for (int k = 0; k < 5; ++k) {
        g[3 * k + 0] += dq[k] * ax;
        g[3 * k + 1] += dq[k] * ay;
        g[3 * k + 2] += dq[k] * az;
      }
    }
    const double inv_v = 1.0 / mesh_.volume[sz(c)];
    float* gc = grad + sz(c) * n_grad;
    for (int k = 0; k < 15; ++k) gc[k] = static_cast<float>(g[k] * inv_v);
    gc[15] = 0.0f;
  });
}

// 4. Interior faces: TVD face values on both sides (Eqs. 2.11–2.12), then the flux.
template <class Lim, class FluxTag, bool Moving>
void Residual::interior_faces(const Eigen::Vector3d& vo, const Eigen::Vector3d& om, LimiterValues limiter) {
  const double g = free_stream_.gas.gamma, inv_g = 1.0 / g;
  const index_t* own = mesh_.owner.data();
  const index_t* nei = mesh_.neighbour.data();
  const double* w = mesh_.weight.data();
  const double *sx = mesh_.sx.data(), *sy = mesh_.sy.data(), *szv = mesh_.sz.data();
  const double *gx = mesh_.gx.data(), *gy = mesh_.gy.data(), *gz = mesh_.gz.data();
  const double* cell = prim_.data();
  const float* grad = grad_.data();
  double* out = flux_.data();
  float* wave = wave_.data();
  const double vox = vo.x(), voy = vo.y(), voz = vo.z(), omx = om.x(), omy = om.y(), omz = om.z();
  double* psi_out = limiter.record;
  const double* psi_in = limiter.use;
  parallel_for(mesh_.n_interior_faces, [&](index_t fi) {
    const std::size_t f = sz(fi);
    const std::size_t o = sz(own[f]), n = sz(nei[f]);
    const double* qp = cell + o * n_prim;
    const double* qn = cell + n * n_prim;
    const double wo = w[f], wn = 1.0 - wo;
    double lv[5], rv[5];
    if constexpr (std::is_same_v<Lim, LimiterNone>) {
      // Unlimited: both sides take the linear interpolate.
      for (int k = 0; k < 5; ++k) lv[k] = rv[k] = qp[k] + wn * (qn[k] - qp[k]);
    } else if (psi_in) {  // frozen limiter: Ψ_f = Ψ_P + (1 − w) ψ_P Δ, Ψ_N − w ψ_N Δ
      const double* ps = psi_in + 10 * f;
      for (int k = 0; k < 5; ++k) {
        const double delta = qn[k] - qp[k];
        lv[k] = qp[k] + wn * (ps[k] * delta);
        rv[k] = qn[k] - wo * (ps[5 + k] * delta);
      }
    } else {
      const float* gp = grad + o * n_grad;
      const float* gn = grad + n * n_grad;
      const double dx = qn[5] - qp[5], dy = qn[6] - qp[6], dz = qn[7] - qp[7];
      for (int k = 0; k < 5; ++k) {
        const double delta = qn[k] - qp[k];
        const double dp = dx * gp[3 * k] + dy * gp[3 * k + 1] + dz * gp[3 * k + 2];
        const double dn = dx * gn[3 * k] + dy * gn[3 * k + 1] + dz * gn[3 * k + 2];
        // ψ(r)Δ with rΔ = 2d·∇Ψ − Δ (Eqs. 2.11–2.12).
        const double il = Lim::increment(2.0 * dp - delta, delta), ir = Lim::increment(2.0 * dn - delta, delta);
        lv[k] = qp[k] + wn * il;
        rv[k] = qn[k] - wo * ir;
        if (psi_out) {  // ψ = increment/Δ (increment is 0 when Δ is)
          psi_out[10 * f + k] = delta != 0.0 ? il / delta : 0.0;
          psi_out[10 * f + 5 + k] = delta != 0.0 ? ir / delta : 0.0;
        }
      }
    }
    const Primitive l{lv[0], lv[1], lv[2], lv[3], lv[0] * lv[4] * inv_g};
    const Primitive r{rv[0], rv[1], rv[2], rv[3], rv[0] * rv[4] * inv_g};
    const double s0 = sx[f], s1 = sy[f], s2 = szv[f];
    const double mag = std::sqrt(s0 * s0 + s1 * s1 + s2 * s2);
    double phi_s = 0.0;
    if constexpr (Moving) phi_s = vox * s0 + voy * s1 + voz * s2 + omx * gx[f] + omy * gy[f] + omz * gz[f];
    // T = c² in solver units, so c = √T.
    const FaceFlux ff = flux_central_upwind<FluxTag>(l, r, std::sqrt(lv[4]), std::sqrt(rv[4]), s0, s1, s2, mag, phi_s, g);
    double* o5 = out + f * n_flux;
    o5[0] = ff.mass, o5[1] = ff.mom_x, o5[2] = ff.mom_y, o5[3] = ff.mom_z, o5[4] = ff.energy;
    wave[f] = static_cast<float>(ff.wave_area);
  });
}

// 5. Boundary faces: the exact flux of the boundary state; a slip wall passes no mass.
void Residual::boundary_faces(const Eigen::Vector3d& vo, const Eigen::Vector3d& om, bool moving) {
  const double g = free_stream_.gas.gamma;
  const index_t ni = mesh_.n_interior_faces;
  for (std::size_t p = 0; p < mesh_.patches.size(); ++p) {
    const FvPatch& patch = mesh_.patches[p];
    const bool wall = patch_bc_[p] == BoundaryCondition::slip_wall;
    parallel_for(patch.n_faces(), [&](index_t k) {
      const std::size_t f = sz(patch.begin + k);
      const double s0 = mesh_.sx[f], s1 = mesh_.sy[f], s2 = mesh_.sz[f];
      const double mag = std::sqrt(s0 * s0 + s1 * s1 + s2 * s2);
      const double phi_s = moving ? vo.x() * s0 + vo.y() * s1 + vo.z() * s2 + om.x() * mesh_.gx[f] +
                                        om.y() * mesh_.gy[f] + om.z() * mesh_.gz[f]
                                  : 0.0;
      const double* q = &bstate_[(f - sz(ni)) * 5];
      const Primitive b{q[0], q[1], q[2], q[3], q[0] * q[4] / g};
      double* o5 = &flux_[f * n_flux];
      if (wall) {
        o5[0] = 0.0, o5[1] = b.p * s0, o5[2] = b.p * s1, o5[3] = b.p * s2, o5[4] = b.p * phi_s;
        wave_[f] = static_cast<float>(std::sqrt(q[4]) * mag);
      } else {
        const FaceFlux ff = flux_euler_area(b, s0, s1, s2, mag, phi_s, g);
        o5[0] = ff.mass, o5[1] = ff.mom_x, o5[2] = ff.mom_y, o5[3] = ff.mom_z, o5[4] = ff.energy;
        wave_[f] = static_cast<float>(ff.wave_area);
      }
    });
  }
}

// 6. Gather: dU/dt = −(1/V) Σ_f ±F_f, momentum turned from body to inertial axes.
void Residual::gather(const Eigen::Matrix3d& rm, State& dudt) {
  const index_t* off = mesh_.cell_face_offsets.data();
  const index_t* cf = mesh_.cell_faces.data();
  const double* fl = flux_.data();
  const float* wv = wave_.data();
  const double r00 = rm(0, 0), r01 = rm(0, 1), r02 = rm(0, 2), r10 = rm(1, 0), r11 = rm(1, 1),
               r12 = rm(1, 2), r20 = rm(2, 0), r21 = rm(2, 1), r22 = rm(2, 2);
  double *drho = dudt.rho.data(), *dmx = dudt.mx.data(), *dmy = dudt.my.data(), *dmz = dudt.mz.data(),
         *de = dudt.energy.data();
  double* ws = wave_sum_.data();
  parallel_for(mesh_.n_cells, [&](index_t c) {
    double a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0;
    for (index_t e = off[c]; e < off[c + 1]; ++e) {
      const index_t ef = cf[e];
      if (ef >= 0) {
        const double* q = fl + sz(ef) * n_flux;
        a0 += q[0], a1 += q[1], a2 += q[2], a3 += q[3], a4 += q[4], a5 += wv[ef];
      } else {
        const double* q = fl + sz(~ef) * n_flux;
        a0 -= q[0], a1 -= q[1], a2 -= q[2], a3 -= q[3], a4 -= q[4], a5 += wv[~ef];
      }
    }
    const std::size_t i = sz(c);
    const double m = -1.0 / mesh_.volume[i];
    drho[i] = m * a0;
    dmx[i] = m * (r00 * a1 + r01 * a2 + r02 * a3);
    dmy[i] = m * (r10 * a1 + r11 * a2 + r12 * a3);
    dmz[i] = m * (r20 * a1 + r21 * a2 + r22 * a3);
    de[i] = m * a4;
    ws[i] = a5;
  });
}

void Residual::evaluate(const State& u, const RigidFrame& frame, State& dudt, LimiterValues limiter) {
  if (limiter.record && limiter.use) throw InputError("solver: limiter values either recorded or used, not both");
  if (u.size() != mesh_.n_cells)
    throw InputError("solver: state has " + std::to_string(u.size()) + " cells, mesh " +
                     std::to_string(mesh_.n_cells));
  if (dudt.size() != mesh_.n_cells) dudt.resize(mesh_.n_cells);
  const Eigen::Matrix3d rt = frame.R.transpose();
  const bool moving = frame.moving();
  const Eigen::Vector3d vo = frame.origin_velocity_body();
  const Eigen::Vector3d om = frame.omega_body;
  const Primitive inf_i = free_stream_.inertial();
  const Vec3 uinf = rt * Vec3(inf_i.u, inf_i.v, inf_i.w);
  const Primitive inf_b{inf_i.rho, uinf.x(), uinf.y(), uinf.z(), inf_i.p};

  auto t0 = Clock::now();
  primitives(u, rt);
  timings_.primitives += since(t0);
  t0 = Clock::now();
  boundary_states(inf_b, vo, om, moving);
  timings_.boundary_states += since(t0);
  t0 = Clock::now();
  // Unlimited interpolation and a frozen limiter need no gradients.
  if (scheme_.limiter != Limiter::none && !limiter.use) gradients();
  timings_.gradients += since(t0);
  t0 = Clock::now();
  dispatch_limiter(scheme_.limiter, [&](auto lim) {
    using L = decltype(lim);
    auto run = [&](auto flux_tag) {
      using F = decltype(flux_tag);
      if (moving) interior_faces<L, F, true>(vo, om, limiter);
      else interior_faces<L, F, false>(vo, om, limiter);
    };
    if (scheme_.flux == FluxScheme::kt) run(FluxKtTag{});
    else run(FluxKnpTag{});
  });
  timings_.faces += since(t0);
  t0 = Clock::now();
  boundary_faces(vo, om, moving);
  timings_.boundary_faces += since(t0);
  t0 = Clock::now();
  gather(frame.R, dudt);
  timings_.gather += since(t0);
  ++timings_.calls;
}

double Residual::time_step(double cfl) const {
  const double dt = parallel_min(mesh_.n_cells, [&](index_t c) {
    return 2.0 * mesh_.volume[sz(c)] / wave_sum_[sz(c)];
  });
  return cfl * dt;
}

void Residual::local_time_steps(double cfl, std::vector<double>& dt) const {
  dt.resize(sz(mesh_.n_cells));
  parallel_for(mesh_.n_cells, [&](index_t c) { dt[sz(c)] = cfl * 2.0 * mesh_.volume[sz(c)] / wave_sum_[sz(c)]; });
}

std::array<double, 5> residual_norms(const State& dudt) {
  const index_t n = dudt.size();
  auto s = parallel_sum<5>(n, [&](index_t i, std::array<double, 5>& acc) {
    const std::size_t k = sz(i);
    acc[0] += dudt.rho[k] * dudt.rho[k];
    acc[1] += dudt.mx[k] * dudt.mx[k];
    acc[2] += dudt.my[k] * dudt.my[k];
    acc[3] += dudt.mz[k] * dudt.mz[k];
    acc[4] += dudt.energy[k] * dudt.energy[k];
  });
  for (double& v : s) v = std::sqrt(v / std::max<index_t>(n, 1));
  return s;
}

}  // namespace dynstab::solver
