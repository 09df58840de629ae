// CGNS nodes shared by the solution files (dynstab/cgns_nodes.hpp, cgns_writers.hpp), libcgns
// 3.4 mid-level API.
#include <cgnslib.h>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "cgns_file.hpp"
#include "cgns_writers.hpp"
#include "dynstab/cgns_nodes.hpp"

namespace dynstab::io {

namespace {

static_assert(std::is_same_v<cgsize_t, mesh::index_t>, "wall connectivity is passed to libcgns as it is");

constexpr Exponents length_exponents{0, 1, 0, 0, 0};

void write_si_units(const mesh::CgnsFile& f, const std::string& where) {
  f.check(cg_dataclass_write(::CGNS_ENUMV(Dimensional)), "write DataClass of " + where);
  f.check(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin),
                         CGNS_ENUMV(Radian)),
          "write DimensionalUnits of " + where);
}

// One value under the node cg_goto last went to, with its exponents or, without,
// DataClass NondimensionalParameter; back at that node after.
void write_scalar(const mesh::CgnsFile& f, const char* name, double value, const std::optional<Exponents>& exponents) {
  const cgsize_t one = 1;
  f.check(cg_array_write(name, CGNS_ENUMV(RealDouble), 1, &one, &value), std::string("write ") + name);
  int index = 0;
  f.check(cg_narrays(&index), std::string("count the arrays beside ") + name);  // the new one is the last
  f.check(cg_gorel(f.fn(), "DataArray_t", index, "end"), std::string("go to ") + name);
  if (exponents)
    f.check(cg_exponents_write(CGNS_ENUMV(RealSingle), exponents->data()), std::string("write exponents of ") + name);
  else
    f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), std::string("write DataClass of ") + name);
  f.check(cg_gorel(f.fn(), "..", 0, "end"), std::string("go back from ") + name);
}

std::string reference_state_description(const ReferenceValues& r) {
  const std::string axes = r.axes == VelocityAxes::body
                               ? "body axes (those of the grid coordinates)"
                               : "inertial axes (those of each frame's moved coordinates)";
  std::string text =
      "Free stream of the solution and the reference quantities of its coefficients. The solver is "
      "non-dimensional: rho_inf = 1, c_inf = 1 (so p_inf = 1/gamma, T_inf = 1), lengths in D, time in D/c_inf. ";
  if (r.dimensional)
    text +=
        "The values here are SI, and so are the FlowSolution fields of DataClass Dimensional: the solver's "
        "density times Density, velocity times VelocitySound, pressure times Density*VelocitySound^2, "
        "temperature times Temperature. A FlowSolution of DataClass NormalizedByUnknownDimensional (RestartState) "
        "is in the solver's units. ";
  else
    text += "The values here and the FlowSolution fields are in the solver's units. ";
  text += "Grid coordinates are in units of D = LengthReference; times in D/c_inf = LengthReference/VelocitySound. "
          "VelocityX/Y/Z are in " +
          axes +
          ". CoefPressure = (p - p_inf)/Coef_PressureDynamic, Coef_PressureDynamic = 0.5 rho_inf V^2; the load "
          "coefficients (forces.csv) are on the reference area Coef_Area = pi D^2/4 and length Coef_Length = D, "
          "moments about the CG.";
  return text;
}

}  // namespace

void write_reference_state(const mesh::CgnsFile& f, int base, const ReferenceValues& r) {
  struct Quantity {
    const char* name;
    double value;
    std::optional<Exponents> exponents;  // none: NondimensionalParameter
  };
  const Quantity quantities[] = {
      {"Mach", r.mach, std::nullopt},
      {"Density", r.density, Exponents{1, -3, 0, 0, 0}},
      {"Pressure", r.pressure, Exponents{1, -1, -2, 0, 0}},
      {"Temperature", r.temperature, Exponents{0, 0, 0, 1, 0}},
      {"VelocitySound", r.sound_speed, Exponents{0, 1, -1, 0, 0}},
      {"VelocityMagnitude", r.velocity_magnitude, Exponents{0, 1, -1, 0, 0}},
      {"VelocityX", r.velocity[0], Exponents{0, 1, -1, 0, 0}},
      {"VelocityY", r.velocity[1], Exponents{0, 1, -1, 0, 0}},
      {"VelocityZ", r.velocity[2], Exponents{0, 1, -1, 0, 0}},
      {"LengthReference", r.length, length_exponents},
      {"Coef_PressureDynamic", r.dynamic_pressure, Exponents{1, -1, -2, 0, 0}},
      {"Coef_Area", r.area, Exponents{0, 2, 0, 0, 0}},
      {"Coef_Length", r.length, length_exponents},
  };
  f.check(cg_goto(f.fn(), base, "end"), "go to the base");
  f.check(cg_state_write(reference_state_description(r).c_str()), "write ReferenceState");
  f.check(cg_goto(f.fn(), base, "ReferenceState_t", 1, "end"), "go to ReferenceState");
  if (r.dimensional)
    write_si_units(f, "ReferenceState");
  else
    f.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "write DataClass of ReferenceState");
  for (const Quantity& q : quantities) write_scalar(f, q.name, q.value, q.exponents);
}

void write_flow_equation_set(const mesh::CgnsFile& f, int base, const ReferenceValues& r) {
  f.check(cg_goto(f.fn(), base, "end"), "go to the base");
  f.check(cg_equationset_write(3), "write FlowEquationSet");
  f.check(cg_goto(f.fn(), base, "FlowEquationSet_t", 1, "end"), "go to FlowEquationSet");
  if (r.dimensional)
    write_si_units(f, "FlowEquationSet");
  else
    f.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "write DataClass of FlowEquationSet");
  f.check(cg_governing_write(CGNS_ENUMV(Euler)), "write GoverningEquations");
  f.check(cg_model_write("GasModel_t", CGNS_ENUMV(Ideal)), "write GasModel");
  f.check(cg_goto(f.fn(), base, "FlowEquationSet_t", 1, "GasModel_t", 1, "end"), "go to GasModel");
  write_scalar(f, "SpecificHeatRatio", r.gamma, std::nullopt);
  write_scalar(f, "IdealGasConstant", r.gas_constant, Exponents{0, 2, -2, -1, 0});
}

void write_convergence_history(const mesh::CgnsFile& f, int base, const ResidualHistory& history) {
  const std::size_t n = history.rows.size();
  if (n == 0) return;
  const cgsize_t length = static_cast<cgsize_t>(n);
  // A column as an array: NaN where a row has no value; none when no row has one.
  const auto column = [&](const auto& value_of) -> std::optional<std::vector<double>> {
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    bool any = false;
    for (std::size_t i = 0; i < n; ++i)
      if (const std::optional<double> x = value_of(history.rows[i])) v[i] = *x, any = true;
    if (!any) return std::nullopt;
    return v;
  };
  const std::string norms =
      "One row per iteration of the solve, the iteration numbers in IterationData/IterationValues (the rows of "
      "residuals.csv). RSDMassRMS, RSDMomentumXRMS, RSDMomentumYRMS, RSDMomentumZRMS, RSDEnergyRMS: the L2 norm "
      "over the cells of the residual of the density, x-, y-, z-momentum and energy equations relative to its "
      "value at the first iteration (the same ratio as of the RMS). CHGLoadCoefficientsMax: the largest change "
      "of a load coefficient over the convergence window. IterationData/CourantNumber: the Courant number of the "
      "pseudo-time step. NaN: no value at that iteration (the load change before a full window); an array that "
      "is absent: the method does not compute it.";
  f.check(cg_goto(f.fn(), base, "end"), "go to the base");
  f.check(cg_convergence_write(static_cast<int>(n), norms.c_str()), "write GlobalConvergenceHistory");
  f.check(cg_goto(f.fn(), base, "ConvergenceHistory_t", 1, "end"), "go to GlobalConvergenceHistory");
  f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), "write DataClass of GlobalConvergenceHistory");
  const auto write_array = [&](const char* name, const std::vector<double>& v) {
    f.check(cg_array_write(name, CGNS_ENUMV(RealDouble), 1, &length, v.data()), std::string("write ") + name);
  };
  for (std::size_t k = 0; k < 5; ++k)
    if (const auto v = column([k](const ResidualRow& r) { return r.residual[k]; }))
      write_array(convergence_residual_names[k], *v);
  if (const auto v = column([](const ResidualRow& r) { return r.load_change; }))
    write_array(convergence_load_change_name, *v);

  f.check(cg_user_data_write(convergence_iteration_data_name), "write IterationData");
  f.check(cg_goto(f.fn(), base, "ConvergenceHistory_t", 1, "UserDefinedData_t", 1, "end"), "go to IterationData");
  f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), "write DataClass of IterationData");
  std::vector<int> iterations(n);
  for (std::size_t i = 0; i < n; ++i) iterations[i] = static_cast<int>(history.rows[i].iteration);
  f.check(cg_array_write(convergence_iteration_values_name, CGNS_ENUMV(Integer), 1, &length, iterations.data()),
          "write IterationValues");
  if (const auto v = column([](const ResidualRow& r) { return r.cfl; })) write_array(convergence_cfl_name, *v);
}

std::vector<double> WallSurface::in_element_order(std::span<const double> per_wall_face) const {
  std::vector<double> out(wall_face.size());
  for (std::size_t e = 0; e < wall_face.size(); ++e) out[e] = per_wall_face[wall_face[e]];
  return out;
}

std::array<std::vector<double>, 3> WallSurface::coordinates(std::span<const double> x, std::span<const double> y,
                                                            std::span<const double> z) const {
  std::array<std::vector<double>, 3> out;
  for (auto& c : out) c.reserve(nodes.size());
  for (const mesh::index_t n : nodes) {
    const auto i = static_cast<std::size_t>(n);
    out[0].push_back(x[i]);
    out[1].push_back(y[i]);
    out[2].push_back(z[i]);
  }
  return out;
}

WallSurface wall_surface(const mesh::UnstructuredMesh& mesh) {
  WallSurface w;
  std::vector<mesh::index_t> wall_node(static_cast<std::size_t>(mesh.n_nodes()), -1);
  std::size_t first_face = 0;  // wall face index of the patch's first face
  for (const mesh::Patch& p : mesh.patches) {
    if (p.kind != mesh::PatchKind::wall) continue;
    for (const int nodes_per_face : {4, 3}) {
      WallSurface::Section s{nodes_per_face == 4 ? p.family : p.family + "_TRI_3", nodes_per_face == 4, {}};
      for (mesh::index_t k = 0; k < p.n_faces(); ++k) {
        const auto b = p.face_offsets[static_cast<std::size_t>(k)], e = p.face_offsets[static_cast<std::size_t>(k) + 1];
        if (e - b != nodes_per_face) continue;
        for (mesh::index_t j = b; j < e; ++j) {
          const mesh::index_t node = p.face_nodes[static_cast<std::size_t>(j)];
          mesh::index_t& wn = wall_node[static_cast<std::size_t>(node)];
          if (wn < 0) {
            wn = static_cast<mesh::index_t>(w.nodes.size());
            w.nodes.push_back(node);
          }
          s.connectivity.push_back(wn + 1);
        }
        w.wall_face.push_back(first_face + static_cast<std::size_t>(k));
      }
      if (!s.connectivity.empty()) w.sections.push_back(std::move(s));
    }
    first_face += static_cast<std::size_t>(p.n_faces());
  }
  return w;
}

int write_wall_base(const mesh::CgnsFile& f, const char* name, const char* zone_name, const WallSurface& wall,
                    const mesh::UnstructuredMesh& mesh) {
  int base = 0, zone = 0, index = 0;
  f.check(cg_base_write(f.fn(), name, 2, 3, &base), "write the wall base");
  cgsize_t size[3] = {static_cast<cgsize_t>(wall.nodes.size()), static_cast<cgsize_t>(wall.n_elements()), 0};
  f.check(cg_zone_write(f.fn(), base, zone_name, size, CGNS_ENUMV(Unstructured), &zone), "write the wall zone");
  f.check(cg_goto(f.fn(), base, "end"), "go to the wall base");
  f.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "write the wall base's DataClass");
  const auto xyz = wall.coordinates(mesh.x, mesh.y, mesh.z);
  const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int d = 0; d < 3; ++d) {
    f.check(cg_coord_write(f.fn(), base, zone, CGNS_ENUMV(RealDouble), names[d], xyz[static_cast<std::size_t>(d)].data(),
                           &index),
            std::string("write wall ") + names[d]);
    f.check(cg_goto(f.fn(), base, "Zone_t", zone, "GridCoordinates", 0, names[d], 0, "end"), "go to a wall coordinate");
    f.check(cg_exponents_write(CGNS_ENUMV(RealSingle), length_exponents.data()), "write wall coordinate exponents");
  }
  cgsize_t next = 1;
  for (const WallSurface::Section& s : wall.sections) {
    const cgsize_t n_elements = static_cast<cgsize_t>(s.connectivity.size() / (s.quad ? 4 : 3));
    f.check(cg_section_write(f.fn(), base, zone, s.name.c_str(), s.quad ? CGNS_ENUMV(QUAD_4) : CGNS_ENUMV(TRI_3), next,
                             next + n_elements - 1, 0, s.connectivity.data(), &index),
            "write wall section " + s.name);
    next += n_elements;
  }
  return base;
}

void write_cell_fields(const mesh::CgnsFile& f, int base, int zone, const char* solution_name,
                       std::span<const CellField> fields, FieldUnits units, FieldPrecision precision) {
  int sol = 0;
  f.check(cg_sol_write(f.fn(), base, zone, solution_name, CGNS_ENUMV(CellCenter), &sol),
          std::string("write ") + solution_name);
  f.check(cg_goto(f.fn(), base, "Zone_t", zone, "FlowSolution_t", sol, "end"), std::string("go to ") + solution_name);
  if (units == FieldUnits::si)
    write_si_units(f, solution_name);
  else
    f.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "write DataClass");
  const bool single = precision == FieldPrecision::real_single;
  std::vector<float> rounded;
  for (const CellField& c : fields) {
    int fi = 0;
    if (single) rounded.assign(c.values.begin(), c.values.end());  // rounded to nearest
    f.check(cg_field_write(f.fn(), base, zone, sol, single ? CGNS_ENUMV(RealSingle) : CGNS_ENUMV(RealDouble),
                           c.name.c_str(), single ? static_cast<const void*>(rounded.data()) : c.values.data(), &fi),
            "write field " + c.name);
    f.check(cg_goto(f.fn(), base, "Zone_t", zone, "FlowSolution_t", sol, "DataArray_t", fi, "end"),
            "go to field " + c.name);
    if (c.exponents)
      f.check(cg_exponents_write(CGNS_ENUMV(RealSingle), c.exponents->data()), "write exponents of " + c.name);
    else
      f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), "write DataClass of " + c.name);
  }
}

}  // namespace dynstab::io
