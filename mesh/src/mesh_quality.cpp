// Mesh quality report (mesh_quality.hpp). Non-orthogonality, skewness and aspect ratio are
// OpenFOAM v1912 checkMesh's (primitiveMeshTools: faceOrthogonality, faceSkewness,
// boundaryFaceSkewness, cellClosedness; polyMesh::checkFaceOrthogonality), on checkMesh's own
// face and cell centres; the scaled Jacobian is Verdict's.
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

constexpr double root_vsmall = 1e-150;  // OpenFOAM's ROOTVSMALL in double precision
constexpr double vsmall = 1e-300;       // OpenFOAM's VSMALL
constexpr std::size_t max_listed_invalid = 20;

// checkMesh's geometry (OpenFOAM primitiveMeshFaceCentresAndAreas and
// primitiveMeshCellCentresAndVols), in its order of operations so that its figures come out
// to round-off. A quad's area is the sum over the four triangles about its node mean, as in
// mesh_metrics.hpp, but its centre weights the triangles' centroids by their areas'
// magnitudes (mesh_metrics: by their projections on the face normal); a cell's centre and
// volume come from one pyramid per face, apex at the mean of the cell's face centres
// (mesh_metrics: tetrahedra on the triangles, apex at the node mean). The centres agree with
// mesh_metrics' where every face is planar; the volumes agree for any triangle or quad (a
// quad's triangles about its node mean x̄ each have S_t·x̄_t = S_t·x̄, and the centre's offset
// from x̄ is in the plane of S_f).
struct CheckMeshGeometry {
  std::vector<Vec3> face_centre, face_area;  // [n_faces], area vectors as MeshFaces orients
  std::vector<Vec3> cell_centre;             // [n_cells]
  std::vector<double> cell_volume;           // [n_cells]
};

CheckMeshGeometry checkmesh_geometry(const UnstructuredMesh& mesh, const MeshFaces& faces) {
  const index_t n_faces = faces.n_faces(), n_internal = faces.n_internal();
  const index_t n_cells = mesh.n_cells();
  CheckMeshGeometry g;
  g.face_centre.resize(static_cast<std::size_t>(n_faces));
  g.face_area.resize(static_cast<std::size_t>(n_faces));
#pragma omp parallel for schedule(static)
  for (index_t f = 0; f < n_faces; ++f) {
    const auto nodes = faces.nodes(f);
    const auto n = static_cast<index_t>(nodes.size());
    if (n == 3) {
      const Vec3 a = node_position(mesh, nodes[0]), b = node_position(mesh, nodes[1]),
                 c = node_position(mesh, nodes[2]);
      g.face_centre[f] = (1.0 / 3.0) * (a + b + c);
      g.face_area[f] = 0.5 * (b - a).cross(c - a);
      continue;
    }
    Vec3 mean = node_position(mesh, nodes[0]);
    for (index_t i = 1; i < n; ++i) mean += node_position(mesh, nodes[i]);
    mean /= static_cast<double>(n);
    Vec3 sum_n = Vec3::Zero(), sum_ac = Vec3::Zero();
    double sum_a = 0.0;
    for (index_t i = 0; i < n; ++i) {
      const Vec3 p = node_position(mesh, nodes[i]), next = node_position(mesh, nodes[(i + 1) % n]);
      const Vec3 normal = (next - p).cross(mean - p);  // twice the triangle's area vector
      const double a = normal.norm();
      sum_n += normal;
      sum_a += a;
      sum_ac += a * (p + next + mean);
    }
    if (sum_a < root_vsmall) {  // a collapsed face
      g.face_centre[f] = mean;
      g.face_area[f] = Vec3::Zero();
    } else {
      g.face_centre[f] = (1.0 / 3.0) * sum_ac / sum_a;
      g.face_area[f] = 0.5 * sum_n;
    }
  }
  std::vector<Vec3> estimate(static_cast<std::size_t>(n_cells), Vec3::Zero());
  std::vector<int> n_cell_faces(static_cast<std::size_t>(n_cells), 0);
  for (index_t f = 0; f < n_faces; ++f) {
    estimate[faces.owner[f]] += g.face_centre[f];
    ++n_cell_faces[faces.owner[f]];
  }
  for (index_t f = 0; f < n_internal; ++f) {
    estimate[faces.neighbour[f]] += g.face_centre[f];
    ++n_cell_faces[faces.neighbour[f]];
  }
  for (index_t c = 0; c < n_cells; ++c) estimate[c] /= static_cast<double>(n_cell_faces[c]);
  g.cell_centre.assign(static_cast<std::size_t>(n_cells), Vec3::Zero());
  g.cell_volume.assign(static_cast<std::size_t>(n_cells), 0.0);
  // Each face's pyramid: 3 V = S_f·(x_f − x̂_c) (outward S_f), centroid ¾ x_f + ¼ x̂_c.
  auto add_pyramid = [&](index_t f, index_t c, double sign) {
    const double pyramid_3v = sign * g.face_area[f].dot(g.face_centre[f] - estimate[c]);
    g.cell_centre[c] += pyramid_3v * ((3.0 / 4.0) * g.face_centre[f] + (1.0 / 4.0) * estimate[c]);
    g.cell_volume[c] += pyramid_3v;
  };
  for (index_t f = 0; f < n_faces; ++f) add_pyramid(f, faces.owner[f], 1.0);
  for (index_t f = 0; f < n_internal; ++f) add_pyramid(f, faces.neighbour[f], -1.0);
  for (index_t c = 0; c < n_cells; ++c) {
    if (std::abs(g.cell_volume[c]) > vsmall) g.cell_centre[c] /= g.cell_volume[c];
    else g.cell_centre[c] = estimate[c];
    g.cell_volume[c] *= 1.0 / 3.0;
  }
  return g;
}

// checkMesh's skewness of face f seen from the owner centre c_o along d (the centre line to
// the neighbour; at a boundary face, the normal through c_o): the distance from the face
// centre to where c_o + t d crosses the face plane, over the face's extent in that
// direction, which is at least `min_extent` |d|.
double skewness(const UnstructuredMesh& mesh, const MeshFaces& faces, const CheckMeshGeometry& g,
                index_t f, const Vec3& c_o, const Vec3& d, double min_extent) {
  const Vec3& s = g.face_area[f];
  const Vec3& xf = g.face_centre[f];
  const Vec3 c_pf = xf - c_o;
  const Vec3 sv = c_pf - (s.dot(c_pf) / (s.dot(d) + root_vsmall)) * d;  // centre − crossing point
  const Vec3 sv_hat = sv / (sv.norm() + root_vsmall);
  double fd = min_extent * d.norm() + root_vsmall;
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

MeshQuality compute_quality(const UnstructuredMesh& mesh) { return compute_quality(mesh, build_faces(mesh)); }

MeshQuality compute_quality(const UnstructuredMesh& mesh, const MeshFaces& faces) {
  MeshQuality q;
  const index_t n_cells = mesh.n_cells();
  const index_t n_faces = faces.n_faces();
  const index_t n_internal = faces.n_internal();
  q.n_nodes = mesh.n_nodes();
  q.n_cells = n_cells;
  q.n_faces = n_faces;
  q.n_internal_faces = n_internal;
  const CheckMeshGeometry cm = checkmesh_geometry(mesh, faces);

  // 1. Per cell: type, volume (the cell's own, from its node order: an inverted cell's is
  // negative, where the face list's orientation would hide it), scaled Jacobian; aspect
  // ratio from the cell's faces.
  std::vector<double> volume(static_cast<std::size_t>(n_cells)), sj(static_cast<std::size_t>(n_cells));
#pragma omp parallel for schedule(static)
  for (index_t c = 0; c < n_cells; ++c) {
    volume[c] = cell_metrics(mesh, c).volume;
    sj[c] = scaled_jacobian(mesh, c);
  }
  std::vector<Vec3> projected(static_cast<std::size_t>(n_cells), Vec3::Zero());  // Σ_f |S_f,k|
  for (index_t f = 0; f < n_faces; ++f) {
    const Vec3 a = cm.face_area[f].cwiseAbs();
    projected[faces.owner[f]] += a;
    if (f < n_internal) projected[faces.neighbour[f]] += a;
  }
  MaxAt max_vol, neg_min_vol, neg_min_sj, max_ar;
  for (index_t c = 0; c < n_cells; ++c) {
    (mesh.cell_size(c) == 8 ? q.n_hexa : q.n_penta) += 1;
    const double v = volume[c];
    q.total_volume += v;
    max_vol.take(v, c);
    neg_min_vol.take(-v, c);
    neg_min_sj.take(-sj[c], c);
    if (!(v > 0.0) || !(sj[c] > 0.0)) {
      ++q.n_invalid_cells;
      if (q.invalid_cells.size() < max_listed_invalid) q.invalid_cells.push_back(c);
    }
    const Vec3& p = projected[c];
    const double hydraulic = p.sum() / (6.0 * std::pow(std::max(root_vsmall, cm.cell_volume[c]), 2.0 / 3.0));
    max_ar.take(std::max(p.maxCoeff() / (p.minCoeff() + root_vsmall), hydraulic), c);
  }
  q.max_volume = max_vol.value;
  q.min_volume = -neg_min_vol.value;
  q.min_volume_cell = neg_min_vol.at;
  q.min_scaled_jacobian = -neg_min_sj.value;
  q.min_scaled_jacobian_cell = neg_min_sj.at;
  q.max_aspect_ratio = std::max(max_ar.value, 0.0);
  q.max_aspect_ratio_cell = max_ar.at;

  // 2. Per face: non-orthogonality and growth ratio (internal), skewness (all).
  MaxAt min_cos_negated, max_skew, max_growth;
  double sum_cos = 0.0;
  for (index_t f = 0; f < n_faces; ++f) {
    const index_t o = faces.owner[f];
    const Vec3& c_o = cm.cell_centre[o];
    const Vec3& s = cm.face_area[f];
    if (f < n_internal) {
      const index_t nb = faces.neighbour[f];
      const Vec3 d = cm.cell_centre[nb] - c_o;
      const double cos_angle = d.dot(s) / (d.norm() * s.norm() + root_vsmall);
      sum_cos += cos_angle;
      min_cos_negated.take(-cos_angle, f);
      max_skew.take(skewness(mesh, faces, cm, f, c_o, d, 0.2), f);
      const double vo = volume[o], vn = volume[nb];
      if (vo > 0.0 && vn > 0.0) max_growth.take(std::max(vo / vn, vn / vo), f);
    } else {
      const double mag = s.norm();
      const Vec3 n_hat = mag < root_vsmall ? Vec3::Zero() : Vec3(s / mag);
      const Vec3 d = n_hat * n_hat.dot(cm.face_centre[f] - c_o);
      max_skew.take(skewness(mesh, faces, cm, f, c_o, d, 0.4), f);
    }
  }
  // As checkMesh: the angles of the smallest and of the mean cosine (acos of a cosine at
  // 1 − round-off gives an orthogonal mesh's maximum as ~1e-6°, as checkMesh prints it).
  auto degrees_of = [](double cos_angle) {
    return std::acos(std::clamp(cos_angle, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  };
  q.max_non_orthogonality = n_internal > 0 ? degrees_of(-min_cos_negated.value) : 0.0;
  q.max_non_orthogonality_face = min_cos_negated.at;
  q.mean_non_orthogonality = n_internal > 0 ? degrees_of(sum_cos / n_internal) : 0.0;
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
     << "  non-orthogonality   max " << q.max_non_orthogonality << " deg, average "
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
