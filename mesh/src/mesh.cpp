// Small helpers of the mesh contract (mesh.hpp).
#include "dynstab/mesh.hpp"

#include <algorithm>

#include "dynstab/errors.hpp"

namespace dynstab::mesh {

std::string family_fin(int k) {
  if (k < 1) throw InputError("family_fin: fin number must be >= 1, got " + std::to_string(k));
  return "fin" + std::to_string(k);
}

std::string_view patch_kind_name(PatchKind kind) {
  switch (kind) {
    case PatchKind::wall: return "wall";
    case PatchKind::farfield: return "farfield";
    case PatchKind::outlet: return "outlet";
  }
  return "unknown";
}

const Patch* UnstructuredMesh::find_patch(std::string_view family) const {
  auto it = std::find_if(patches.begin(), patches.end(),
                         [&](const Patch& p) { return p.family == family; });
  return it == patches.end() ? nullptr : &*it;
}

}  // namespace dynstab::mesh
