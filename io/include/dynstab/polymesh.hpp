// OpenFOAM polyMesh export of an UnstructuredMesh, so the same mesh runs in rhoCentralFoam
// side by side (docs/design.md §3, §8), and the system/ dictionaries that make the folder
// an OpenFOAM case (checkMesh -case DIR runs on it as written).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "dynstab/mesh.hpp"
#include "dynstab/mesh_metrics.hpp"

namespace dynstab::mesh {

/// OpenFOAM's two file formats: text, or each list's entries as the machine's raw bytes
/// between its brackets (32-bit labels, 64-bit scalars, as the header's `arch` says).
enum class FoamFormat : std::uint8_t { ascii, binary };
/// "ascii", "binary" (the FoamFile header's `format` and controlDict's `writeFormat`).
std::string_view foam_format_name(FoamFormat format);

/// The case layout, relative to the case folder.
inline constexpr const char* foam_polymesh_dir = "constant/polyMesh";
inline constexpr const char* foam_system_dir = "system";
inline constexpr std::array<const char*, 5> foam_polymesh_files = {"points", "faces", "owner",
                                                                   "neighbour", "boundary"};
inline constexpr std::array<const char*, 3> foam_system_files = {"controlDict", "fvSchemes",
                                                                 "fvSolution"};

/// Writes `folder` (e.g. CASE/constant/polyMesh) with the files points, faces, owner,
/// neighbour and boundary, readable by OpenFOAM v1912: internal faces first, ordered
/// by owner then neighbour (owner the lower cell index, normal from owner to neighbour),
/// then the boundary faces patch by patch in mesh.patches order; walls are type `wall`,
/// far field and outlet type `patch`. Lengths as in the mesh (units of D); ASCII writes the
/// shortest decimal that reads back to the same double, so both formats carry the mesh
/// exactly. In binary, faces is a faceCompactList (offsets, then nodes) as OpenFOAM writes
/// it, and boundary stays text (as OpenFOAM keeps it). The folder is written beside the
/// target under a temporary name and then renamed onto it, replacing an existing one.
/// Throws IoError, or CheckError if the face list cannot be built.
void write_polymesh(const std::filesystem::path& folder, const UnstructuredMesh& mesh,
                    FoamFormat format = FoamFormat::ascii);
/// Same, with the face list already built (build_faces(mesh)).
void write_polymesh(const std::filesystem::path& folder, const UnstructuredMesh& mesh,
                    const MeshFaces& faces, FoamFormat format = FoamFormat::ascii);

/// Writes `case_dir`/system/controlDict, fvSchemes and fvSolution, each atomically: the
/// dictionaries every OpenFOAM utility reads (controlDict's writeFormat is `format`), with
/// rhoCentralFoam's Kurganov-Noelle-Petrova flux and minmod reconstruction (dynstab's default
/// scheme) for a side-by-side run, which needs its own 0/ fields and thermophysical
/// properties besides. writePrecision 12: checkMesh prints its figures to that many digits.
void write_foam_system(const std::filesystem::path& case_dir, FoamFormat format);

/// The OpenFOAM case in `case_dir`: constant/polyMesh (write_polymesh) and system/
/// (write_foam_system), in `format`.
void write_foam_case(const std::filesystem::path& case_dir, const UnstructuredMesh& mesh,
                     FoamFormat format);

}  // namespace dynstab::mesh
