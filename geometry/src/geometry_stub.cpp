#include "dynstab/geometry.hpp"
namespace dynstab::geometry {
GeometryConfig GeometryConfig::from_section(Section s) { s.finish(); return {}; }
void GeometryConfig::validate(const std::string&) const {}
std::string GeometryConfig::canonical() const { return ""; }
GeometryReport build_geometry(const GeometryConfig&, const std::filesystem::path&) {
  throw NotImplementedError("geometry stage not built yet");
}
}  // namespace dynstab::geometry
