// Wall pressure loads (dynstab/solver/loads.hpp).
#include "dynstab/solver/loads.hpp"

#include <algorithm>

namespace dynstab::solver {

Coefficients load_coefficients(const Eigen::Vector3d& f, const Eigen::Vector3d& m, double q,
                               const LoadReference& ref) {
  const double qs = q * ref.area, qsd = qs * ref.length;
  return {f.x() / qs, f.y() / qs, f.z() / qs, -m.x() / qsd, m.y() / qsd, -m.z() / qsd};
}

Loads integrate_loads(const FvMesh& mesh, const State& u, const FreeStream& fs, const LoadReference& ref) {
  return integrate_loads(mesh, u, fs, ref, {});
}

Loads integrate_loads(const FvMesh& mesh, const State& u, const FreeStream& fs, const LoadReference& ref,
                      std::span<const index_t> faces_of_patch) {
  const double p_inf = fs.pressure();
  const double q = fs.dynamic_pressure();
  const Eigen::Vector3d& rc = ref.cg_body;
  Loads loads;
  loads.total.family = "total";
  for (std::size_t p = 0; p < mesh.patches.size(); ++p) {
    const FvPatch& patch = mesh.patches[p];
    if (patch.kind != mesh::PatchKind::wall) continue;
    PatchLoads pl;
    pl.family = patch.family;
    const index_t end = p < faces_of_patch.size() ? std::min(patch.end, patch.begin + faces_of_patch[p]) : patch.end;
    for (index_t f = patch.begin; f < end; ++f) {
      const std::size_t k = static_cast<std::size_t>(f);
      const Primitive c = u.primitive(mesh.owner[k], fs.gas);
      const double dp = c.p - p_inf;
      const Eigen::Vector3d s(mesh.sx[k], mesh.sy[k], mesh.sz[k]);
      const Eigen::Vector3d g(mesh.gx[k], mesh.gy[k], mesh.gz[k]);
      pl.force += dp * s;
      pl.moment += dp * (g - rc.cross(s));
    }
    pl.coefficients = load_coefficients(pl.force, pl.moment, q, ref);
    loads.total.force += pl.force;
    loads.total.moment += pl.moment;
    loads.patches.push_back(std::move(pl));
  }
  loads.total.coefficients = load_coefficients(loads.total.force, loads.total.moment, q, ref);
  return loads;
}

}  // namespace dynstab::solver
