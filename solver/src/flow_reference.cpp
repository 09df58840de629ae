// The reference quantities of a solution file (dynstab/solver/flow_reference.hpp).
#include "dynstab/solver/flow_reference.hpp"

#include <numbers>

namespace dynstab::solver {

FlowReference FlowReference::in_body_axes(const FreeStream& fs, const std::optional<Dimensional>& dim,
                                          const Eigen::Matrix3d& R) {
  return {fs, dim, R.transpose() * fs.velocity_inertial(), VelocityAxes::body};
}

FlowReference FlowReference::in_inertial_axes(const FreeStream& fs, const std::optional<Dimensional>& dim) {
  return {fs, dim, fs.velocity_inertial(), VelocityAxes::inertial};
}

io::ReferenceValues FlowReference::values() const {
  const FreeStream& fs = free_stream;
  // Scales from the solver's units to the file's: those of flow_fields (output.hpp).
  double density = 1.0, sound_speed = 1.0, pressure = 1.0, temperature = 1.0, length = 1.0;
  if (dimensional) {
    density = dimensional->density();
    sound_speed = dimensional->sound_speed();
    pressure = dimensional->pressure_scale();
    temperature = dimensional->temperature_k;
    length = dimensional->diameter_m;
  }
  const Vec3 v = velocity * sound_speed;
  io::ReferenceValues r;
  r.dimensional = dimensional.has_value();
  r.axes = axes;
  r.mach = fs.mach;
  r.density = density;
  r.pressure = fs.pressure() * pressure;
  r.temperature = fs.gas.temperature(1.0, fs.pressure()) * temperature;
  r.sound_speed = sound_speed;
  r.velocity_magnitude = fs.mach * sound_speed;
  r.velocity = {v.x(), v.y(), v.z()};
  r.length = length;
  r.area = std::numbers::pi / 4 * length * length;
  r.dynamic_pressure = fs.dynamic_pressure() * pressure;
  r.gamma = fs.gas.gamma;
  // p = ρ R T: in the solver's units R = p∞/(ρ∞ T∞) = 1/γ.
  r.gas_constant = dimensional ? dimensional->gas_constant : 1.0 / fs.gas.gamma;
  return r;
}

}  // namespace dynstab::solver
