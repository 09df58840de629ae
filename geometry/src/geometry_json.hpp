// geometry.json writer (internal to the geometry stage).
#pragma once

#include <string>

#include "dynstab/geometry.hpp"

namespace dynstab::geometry {

/// The text of geometry.json for one built geometry.
std::string geometry_json(const GeometryConfig& config, const GeometryReport& report, const BuildOptions& options);

}  // namespace dynstab::geometry
