// Mesh quality report (mesh_quality.hpp). Definitions follow OpenFOAM's checkMesh
// (primitiveMeshTools: faceOrthogonality, faceSkewness, cellClosedness) and Verdict's
// scaled Jacobian.
#include "dynstab/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "dynstab/errors.hpp"

namespace dynstab::mesh {

namespace {

constexpr double vsmall = 1e-300;
constexpr std::size_t max_listed_invalid = 20;

Vec3 cell_centre(const MeshGeometry& g, index_t c) {
  return {g.cell_cx[c], g.cell_cy[c], g.cell_cz[c]};
}
Vec3 face_area(const MeshGeometry& g, index_t f) {
  return {g.face_sx[f], g.face_sy[f], g.face_sz[f]};
}
Vec3 face_centre(const MeshGeometry& g, index_t f) {
  return {g.face_cx[f], g.face_cy[f], g.face_cz[f]};
}

// checkMesh's skewness of face f with owner centre c_o and "neighbour" direction d.
double skewness(const UnstructuredMesh& mesh, const MeshFaces& faces, const MeshGeometry& g,
                index_t f, const Vec3& c_o, const Vec3& d) {
  const Vec3 s = face_area(g, f), xf = face_centre(g, f);
  const Vec3 c_pf = xf - c_o;
  const Vec3 sv = c_pf - (s.dot(c_pf) / (s.dot(d) + vsmall)) * d;  // centre − crossing point
  const Vec3 sv_hat = sv / (sv.norm() + vsmall);
  double fd = 0.2 * d.norm() + vsmall;  // the face's extent along sv
  for (index_t n : faces.nodes(f)) fd = std::max(fd, std::abs(sv_hat.dot(node_position(mesh, n) - xf)));
  return sv.norm() / fd;
}

// Keeps the largest value and where it is.
struct MaxAt {
  double value = -std::numeric_limits<double>::infinity();
  index_t at = -1;
  void take(double v, index_t i) {
    if (v > value || (v == value && i < at)) {
      value = v;
      at = i;
    }
  }
};

}  // namespace

MeshQuality compute_quality(const UnstructuredMesh& mesh) {
  const MeshFaces faces = build_faces(mesh);
  return compute_quality(mesh, faces, compute_geometry(mesh, faces));
}

MeshQuality compute_quality(const UnstructuredMesh& mesh, const MeshFaces& faces,
                            const MeshGeometry& g) {
  MeshQuality q;
  const index_t n_cells = mesh.n_cells();
  const index_t n_faces = faces.n_faces();
  const index_t n_internal = faces.n_internal();
  q.n_nodes = mesh.n_nodes();
  q.n_cells = n_cells;
  q.n_faces = n_faces;
  q.n_internal_faces = n_internal;

  // 1. Per cell: type, volume, scaled Jacobian; aspect ratio from the cell's faces.
  std::vector<double> sj(static_cast<std::size_t>(n_cells));
#pragma omp parallel for schedule(static)
  for (index_t c = 0; c < n_cells; ++c) sj[c] = scaled_jacobian(mesh, c);
  std::vector<Vec3> projected(static_cast<std::size_t>(n_cells), Vec3::Zero());  // Σ|S_f,k|
  std::vector<double> mag_sum(static_cast<std::size_t>(n_cells), 0.0);          // Σ|S_f|
  for (index_t f = 0; f < n_faces; ++f) {
    const Vec3 s = face_area(g, f);
    const Vec3 a = s.cwiseAbs();
    projected[faces.owner[f]] += a;
    mag_sum[faces.owner[f]] += s.norm();
    if (f < n_internal) {
      projected[faces.neighbour[f]] += a;
      mag_sum[faces.neighbour[f]] += s.norm();
    }
  }
  MaxAt max_vol, neg_min_vol, neg_min_sj, max_ar;
  for (index_t c = 0; c < n_cells; ++c) {
    (mesh.cell_size(c) == 8 ? q.n_hexa : q.n_penta) += 1;
    const double v = g.cell_volume[c];
    q.total_volume += v;
    max_vol.take(v, c);
    neg_min_vol.take(-v, c);
    neg_min_sj.take(-sj[c], c);
    if (!(v > 0.0) || !(sj[c] > 0.0)) {
      ++q.n_invalid_cells;
      if (q.invalid_cells.size() < max_listed_invalid) q.invalid_cells.push_back(c);
      continue;  // no aspect ratio of an inverted cell
    }
    const Vec3& p = projected[c];
    const double ar = std::max(p.maxCoeff() / (p.minCoeff() + vsmall),
                               mag_sum[c] / (6.0 * std::cbrt(v * v)));
    max_ar.take(ar, c);
  }
  q.max_volume = max_vol.value;
  q.min_volume = -neg_min_vol.value;
  q.min_volume_cell = neg_min_vol.at;
  q.min_scaled_jacobian = -neg_min_sj.value;
  q.min_scaled_jacobian_cell = neg_min_sj.at;
  q.max_aspect_ratio = std::max(max_ar.value, 0.0);
  q.max_aspect_ratio_cell = max_ar.at;

  // 2. Per face: non-orthogonality and growth ratio (internal), skewness (all).
  MaxAt max_no, max_skew, max_growth;
  double sum_no = 0.0;
  for (index_t f = 0; f < n_faces; ++f) {
    const index_t o = faces.owner[f];
    const Vec3 c_o = cell_centre(g, o);
    const Vec3 s = face_area(g, f);
    Vec3 d;
    if (f < n_internal) {
      const index_t nb = faces.neighbour[f];
      d = cell_centre(g, nb) - c_o;
      // atan2 keeps small angles accurate (acos of a cosine near 1 does not).
      const double angle = std::atan2(d.cross(s).norm(), d.dot(s)) * 180.0 / std::numbers::pi;
      sum_no += angle;
      max_no.take(angle, f);
      const double vo = g.cell_volume[o], vn = g.cell_volume[nb];
      if (vo > 0.0 && vn > 0.0) max_growth.take(std::max(vo / vn, vn / vo), f);
    } else {
      const Vec3 n_hat = s / (s.norm() + vsmall);
      d = n_hat * n_hat.dot(face_centre(g, f) - c_o);
    }
    max_skew.take(skewness(mesh, faces, g, f, c_o, d), f);
  }
  q.max_non_orthogonality = std::max(max_no.value, 0.0);
  q.max_non_orthogonality_face = max_no.at;
  q.mean_non_orthogonality = n_internal > 0 ? sum_no / n_internal : 0.0;
  q.max_skewness = std::max(max_skew.value, 0.0);
  q.max_skewness_face = max_skew.at;
  q.max_growth_ratio = std::max(max_growth.value, 1.0);
  q.max_growth_ratio_face = max_growth.at;

  for (const Patch& p : mesh.patches) q.faces_per_patch.emplace_back(p.family, p.n_faces());
  return q;
}

namespace {

[[noreturn]] void throw_invalid(const UnstructuredMesh& mesh, const MeshQuality& quality,
                                const CellLabel& label);

}  // namespace

void check_cells(const UnstructuredMesh& mesh, const MeshQuality& quality,
                 const CellLabel& label) {
  if (quality.n_invalid_cells > 0) throw_invalid(mesh, quality, label);
}

void check_cell_validity(const UnstructuredMesh& mesh, const CellLabel& label) {
  const index_t n_cells = mesh.n_cells();
  for (index_t c = 0; c < n_cells; ++c)  // sizes first: no exception inside the parallel loop
    if (mesh.cell_size(c) != 8 && mesh.cell_size(c) != 6) local_faces(mesh.cell_size(c));
  std::vector<char> bad(static_cast<std::size_t>(n_cells), 0);
#pragma omp parallel for schedule(static)
  for (index_t c = 0; c < n_cells; ++c)
    bad[c] = !(cell_metrics(mesh, c).volume > 0.0) || !(scaled_jacobian(mesh, c) > 0.0);
  MeshQuality q;
  for (index_t c = 0; c < n_cells; ++c) {
    if (!bad[c]) continue;
    ++q.n_invalid_cells;
    if (q.invalid_cells.size() < max_listed_invalid) q.invalid_cells.push_back(c);
  }
  if (q.n_invalid_cells > 0) throw_invalid(mesh, q, label);
}

namespace {

void throw_invalid(const UnstructuredMesh& mesh, const MeshQuality& quality,
                   const CellLabel& label) {
  std::ostringstream os;
  os << "mesh has " << quality.n_invalid_cells
     << " invalid cells (volume <= 0 or scaled Jacobian <= 0):";
  os << std::setprecision(6);
  for (index_t c : quality.invalid_cells) {
    os << "\n  cell " << c;
    if (label) os << " (" << label(c) << ")";
    os << ": volume " << cell_metrics(mesh, c).volume << ", scaled Jacobian "
       << scaled_jacobian(mesh, c);
  }
  if (quality.n_invalid_cells > static_cast<index_t>(quality.invalid_cells.size()))
    os << "\n  ... and " << quality.n_invalid_cells - static_cast<index_t>(quality.invalid_cells.size())
       << " more";
  throw CheckError(os.str());
}

}  // namespace

std::string quality_json(const MeshQuality& q) {
  nlohmann::ordered_json j;
  j["n_nodes"] = q.n_nodes;
  j["n_cells"] = q.n_cells;
  j["n_hexa"] = q.n_hexa;
  j["n_penta"] = q.n_penta;
  j["n_faces"] = q.n_faces;
  j["n_internal_faces"] = q.n_internal_faces;
  j["total_volume"] = q.total_volume;
  j["min_volume"] = q.min_volume;
  j["min_volume_cell"] = q.min_volume_cell;
  j["max_volume"] = q.max_volume;
  j["min_scaled_jacobian"] = q.min_scaled_jacobian;
  j["min_scaled_jacobian_cell"] = q.min_scaled_jacobian_cell;
  j["max_non_orthogonality_deg"] = q.max_non_orthogonality;
  j["mean_non_orthogonality_deg"] = q.mean_non_orthogonality;
  j["max_non_orthogonality_face"] = q.max_non_orthogonality_face;
  j["max_skewness"] = q.max_skewness;
  j["max_skewness_face"] = q.max_skewness_face;
  j["max_aspect_ratio"] = q.max_aspect_ratio;
  j["max_aspect_ratio_cell"] = q.max_aspect_ratio_cell;
  j["max_growth_ratio"] = q.max_growth_ratio;
  j["max_growth_ratio_face"] = q.max_growth_ratio_face;
  j["n_invalid_cells"] = q.n_invalid_cells;
  j["invalid_cells"] = q.invalid_cells;
  nlohmann::ordered_json patches = nlohmann::ordered_json::object();
  for (const auto& [family, n] : q.faces_per_patch) patches[family] = n;
  j["faces_per_patch"] = patches;
  return j.dump(2) + "\n";
}

void print_quality(std::ostream& os, const MeshQuality& q) {
  const auto flags = os.flags();
  const auto prec = os.precision();
  os << "mesh quality\n"
     << "  cells               " << q.n_cells << " (" << q.n_hexa << " hexa, " << q.n_penta
     << " penta), " << q.n_nodes << " nodes, " << q.n_faces << " faces\n"
     << std::setprecision(4) << std::scientific
     << "  cell volume         min " << q.min_volume << " (cell " << q.min_volume_cell
     << "), max " << q.max_volume << ", total " << q.total_volume << "\n"
     << std::fixed
     << "  min scaled Jacobian " << q.min_scaled_jacobian << " (cell "
     << q.min_scaled_jacobian_cell << ")\n"
     << std::setprecision(2)
     << "  non-orthogonality   max " << q.max_non_orthogonality << " deg, mean "
     << q.mean_non_orthogonality << " deg\n"
     << std::setprecision(3)
     << "  max skewness        " << q.max_skewness << "\n"
     << std::setprecision(1)
     << "  max aspect ratio    " << q.max_aspect_ratio << "\n"
     << std::setprecision(3)
     << "  max growth ratio    " << q.max_growth_ratio << "\n"
     << "  invalid cells       " << q.n_invalid_cells << "\n"
     << "  faces per patch    ";
  for (const auto& [family, n] : q.faces_per_patch) os << " " << family << " " << n;
  os << "\n";
  os.flags(flags);
  os.precision(prec);
}

}  // namespace dynstab::mesh
