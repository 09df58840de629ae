// The time-integration method of a motion run, chosen by name in the case file:
//   explicit        the paper's explicit time-accurate run (the reference of every other)
//   dual_time       BDF2 dual time stepping (dynstab/implicit/dual_time.hpp), every motion
//   rotating_frame  one steady solve in the rolling body frame (rotating_frame.hpp):
//                   constant roll rate at α = 0 only
//   time_spectral   harmonic balance of a periodic motion (time_spectral.hpp): harmonic
//                   pitch only
// Which method applies to which motion, and the default, are in method_applies() and
// default_method(): the fastest method validated for the motion (docs/performance.md).
#pragma once

#include <string>
#include <string_view>

#include "dynstab/errors.hpp"
#include "dynstab/kinematics.hpp"

namespace dynstab::implicit {

enum class Method { explicit_time, dual_time, rotating_frame, time_spectral };
inline constexpr std::string_view method_names[] = {"explicit", "dual_time", "rotating_frame", "time_spectral"};
inline std::string_view method_name(Method m) { return method_names[static_cast<int>(m)]; }

/// The motion a method is chosen for: the one enum of dynstab/kinematics.hpp.
using kinematics::MotionType;

/// Parses a method name; InputError naming `where` (file and key) and the valid choices.
inline Method parse_method(std::string_view name, const std::string& where) {
  for (int i = 0; i < 4; ++i)
    if (name == method_names[i]) return static_cast<Method>(i);
  throw InputError(where + ": unknown method \"" + std::string(name) +
                   "\" (valid: explicit, dual_time, rotating_frame, time_spectral)");
}

/// Whether `m` can compute `motion`; a rolling motion needs α = 0 (and no pitching) for the
/// rotating frame, where the flow is steady in the body frame.
inline bool method_applies(Method m, MotionType motion, double alpha_rad = 0.0) {
  switch (m) {
    case Method::explicit_time:
    case Method::dual_time: return true;
    case Method::rotating_frame: return motion == MotionType::constant_roll_rate && alpha_rad == 0.0;
    case Method::time_spectral: return motion == MotionType::harmonic_pitch;
  }
  return false;
}

/// The fastest method validated for the motion (tests/implicit, docs/performance.md).
inline Method default_method(MotionType motion, double alpha_rad = 0.0) {
  switch (motion) {
    case MotionType::harmonic_pitch: return Method::time_spectral;
    case MotionType::constant_pitch_rate: return Method::dual_time;
    case MotionType::constant_roll_rate: return alpha_rad == 0.0 ? Method::rotating_frame : Method::dual_time;
  }
  return Method::dual_time;
}

/// Throws InputError naming `where` when `m` cannot compute `motion`.
inline void check_method(Method m, MotionType motion, double alpha_rad, const std::string& where) {
  if (!method_applies(m, motion, alpha_rad))
    throw InputError(where + ": method \"" + std::string(method_name(m)) + "\" does not apply to this motion (" +
                     (m == Method::rotating_frame ? "rotating_frame needs constant_roll_rate at alpha = 0"
                                                  : "time_spectral needs harmonic_pitch") + ")");
}

}  // namespace dynstab::implicit
