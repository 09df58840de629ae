// The CGNS nodes that solution.cgns and the motion time series share (layout in
// dynstab/cgns_nodes.hpp), written once here. Internal to dynstab::io.
#pragma once

#include <span>

#include "cgns_file.hpp"
#include "dynstab/cgns_nodes.hpp"
#include "dynstab/residual_history.hpp"

namespace dynstab::io {

/// Writes ReferenceState under base `base`. Throws IoError.
void write_reference_state(const mesh::CgnsFile& f, int base, const ReferenceValues& reference);
/// Writes FlowEquationSet under base `base`. Throws IoError.
void write_flow_equation_set(const mesh::CgnsFile& f, int base, const ReferenceValues& reference);

/// Writes `history` as the GlobalConvergenceHistory of base `base`: Iterations = its rows,
/// NormDefinitions, RSD… arrays of the five residuals and CHGLoadCoefficientsMax, and
/// IterationData (UserDefinedData_t) with IterationValues (Integer) and CourantNumber; all
/// RealDouble, NondimensionalParameter. CGNS arrays cannot be empty where a row has no
/// value: a gap in a column that has values elsewhere is NaN, and a column without any value
/// (a method that does not have it) is not written. Nothing is written for a history
/// without rows. Throws IoError.
void write_convergence_history(const mesh::CgnsFile& f, int base, const ResidualHistory& history);

/// Writes the wall base (CellDimension 2) `name` with one zone `zone_name`: the wall nodes
/// at the mesh's coordinates (RealDouble, lengths in D) and a section per entry of
/// wall.sections. Returns the base's index (its zone is zone 1). Throws IoError.
int write_wall_base(const mesh::CgnsFile& f, const char* name, const char* zone_name, const WallSurface& wall,
                    const mesh::UnstructuredMesh& mesh);

/// Writes FlowSolution_t `solution_name` (CellCenter) of zone `zone` in `units`, each field
/// in `precision` with its DimensionalExponents, or NondimensionalParameter without.
/// Throws IoError.
void write_cell_fields(const mesh::CgnsFile& f, int base, int zone, const char* solution_name,
                       std::span<const CellField> fields, FieldUnits units, FieldPrecision precision);

}  // namespace dynstab::io
