// The motion's side of a CGNS time series (dynstab/solution_series.hpp): the moved
// coordinates of each frame; the file is io::SeriesFile's.
#include "dynstab/solution_series.hpp"

#include <utility>

namespace dynstab::motion {

namespace {

// r_i = r_cg + d_cg + R (r_b − r_cg) for every node (x, y, z) of the body frame.
io::Coordinates moved(const Placement& placement, std::span<const double> x, std::span<const double> y,
                      std::span<const double> z) {
  io::Coordinates out;
  for (auto& v : out) v.resize(x.size());
  const Eigen::Vector3d shift = placement.cg_body + placement.cg_displacement;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d r(x[i], y[i], z[i]);
    const Eigen::Vector3d m = shift + placement.R * (r - placement.cg_body);
    for (int d = 0; d < 3; ++d) out[static_cast<std::size_t>(d)][i] = m[d];
  }
  return out;
}

}  // namespace

SolutionSeries::SolutionSeries(const std::filesystem::path& path, const mesh::UnstructuredMesh& mesh, bool resumable,
                               FieldPrecision precision, std::optional<solver::FlowReference> reference)
    : mesh_(mesh),
      file_(std::make_unique<io::SeriesFile>(
          path, mesh, resumable, precision,
          reference ? std::optional<io::ReferenceValues>(reference->values()) : std::nullopt)) {}

SolutionSeries::SolutionSeries(const mesh::UnstructuredMesh& mesh, std::unique_ptr<io::SeriesFile> file)
    : mesh_(mesh), file_(std::move(file)) {}

std::unique_ptr<SolutionSeries> SolutionSeries::resume(const std::filesystem::path& path,
                                                       const mesh::UnstructuredMesh& mesh, long last_step,
                                                       FieldPrecision precision) {
  return std::unique_ptr<SolutionSeries>(
      new SolutionSeries(mesh, io::SeriesFile::resume(path, mesh, last_step, precision)));
}

SolutionSeries::~SolutionSeries() = default;

void SolutionSeries::add_frame(int step, double time, const Placement& placement,
                               std::span<const CellField> fields, FieldUnits units,
                               std::span<const CellField> wall_fields) {
  // At the reference placement (or once closed, which add_frame refuses) no coordinates.
  if (file_->closed() || placement.is_reference()) {
    file_->add_frame(step, time, nullptr, fields, units, wall_fields, nullptr);
    return;
  }
  const io::Coordinates nodes = moved(placement, mesh_.x, mesh_.y, mesh_.z);
  io::Coordinates wall_nodes;
  if (!wall_fields.empty()) {
    const io::Coordinates at_rest = file_->wall().coordinates(mesh_.x, mesh_.y, mesh_.z);
    wall_nodes = moved(placement, at_rest[0], at_rest[1], at_rest[2]);
  }
  file_->add_frame(step, time, &nodes, fields, units, wall_fields, &wall_nodes);
}

void SolutionSeries::close() { file_->close(); }

}  // namespace dynstab::motion
