// The mesh file: mesh.cgns, written by the mesher stage and read by the solver and the
// viewers (ParaView, cgnscheck). The mesh itself is the contract of dynstab/mesh.hpp; this
// header is its one CGNS form.
#pragma once

#include <filesystem>
#include <mutex>

#include "dynstab/mesh.hpp"

namespace dynstab::mesh {

/// Writes the mesh as CGNS/HDF5, atomically. Throws IoError. Layout:
///   dynstab (Base_t, cell dim 3, phys dim 3, DataClass NormalizedByUnknownDimensional)
///     <family> (Family_t with FamilyBC_t BCWall | BCFarfield | BCOutflow), one per patch
///     fluid (Zone_t Unstructured)
///       GridCoordinates: CoordinateX/Y/Z (RealDouble)
///       cells, elements 1..n_cells: a HEXA_8 and a PENTA_6 section (cells_HEXA_8,
///         cells_PENTA_6) when the cells come grouped by type, else one MIXED section
///         (cells_MIXED), so the file's cell order is always the mesh's cell order
///       per patch, elements n_cells+1.. in patch order: its quads as a QUAD_4 section
///         named <family>, then its triangles as a TRI_3 section (<family>_TRI_3, or <family>
///         if it has no quads)
///       ZoneBC/<family>: BC_t FamilySpecified, PointRange over the patch's elements,
///         GridLocation FaceCenter, FamilyName <family> (what ParaView shows as a patch)
/// Family names have 1..26 characters. An empty patch is written as its Family_t only.
void write_cgns(const std::filesystem::path& path, const UnstructuredMesh& mesh);
/// libcgns keeps process-global state (its open-file table), so two threads must never be
/// inside it at once: every class that opens a CGNS file holds this lock from cg_open to
/// cg_close (pipeline tasks run concurrently in one process, `dynstab run -j`).
std::recursive_mutex& cgns_library_mutex();

/// Reads a mesh written by write_cgns (other nodes, e.g. FlowSolution_t, are ignored).
/// Each patch comes back with its quads first, then its triangles, each in written order:
/// the mesh exactly as written when every patch lists its quads before its triangles.
/// A BC_t's kind comes from its BCType, or from its family's FamilyBC if FamilySpecified.
/// Throws IoError naming the file and what is missing.
UnstructuredMesh read_cgns(const std::filesystem::path& path);

}  // namespace dynstab::mesh
