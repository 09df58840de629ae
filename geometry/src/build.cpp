#include "dynstab/geometry.hpp"
namespace dynstab::geometry {
GeometryReport build_geometry(const GeometryConfig&, const std::filesystem::path&) {
  throw NotImplementedError("geometry stage not built yet");
}
GeometryConfig read_geometry_json(const std::filesystem::path&) {
  throw NotImplementedError("geometry.json reader not built yet");
}
}  // namespace dynstab::geometry
