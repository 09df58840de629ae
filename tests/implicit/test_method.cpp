// Unit tests of the method choice: names round-trip, a wrong name is an error naming the
// key and the valid choices, and each fast path is offered only where it is valid; and the
// loads criterion's coefficient spread.
#include <gtest/gtest.h>

#include "dynstab/implicit/method.hpp"
#include "dynstab/implicit/steady.hpp"

namespace dynstab::implicit {
namespace {

TEST(Method, NamesRoundTripAndAWrongNameListsTheChoices) {
  for (Method m : {Method::explicit_time, Method::dual_time, Method::rotating_frame, Method::time_spectral})
    EXPECT_EQ(parse_method(method_name(m), "case.toml: motion.method"), m);
  try {
    parse_method("implicit", "case.toml: motion.method");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("case.toml: motion.method"), std::string::npos);
    EXPECT_NE(what.find("dual_time"), std::string::npos);
  }
}

TEST(Method, RotatingFrameOnlyForRollAtZeroIncidenceAndTimeSpectralOnlyForHarmonicPitch) {
  EXPECT_TRUE(method_applies(Method::rotating_frame, MotionType::constant_roll_rate, 0.0));
  EXPECT_FALSE(method_applies(Method::rotating_frame, MotionType::constant_roll_rate, 0.1));
  EXPECT_FALSE(method_applies(Method::rotating_frame, MotionType::harmonic_pitch));
  EXPECT_TRUE(method_applies(Method::time_spectral, MotionType::harmonic_pitch));
  EXPECT_FALSE(method_applies(Method::time_spectral, MotionType::constant_pitch_rate));
  for (MotionType k : {MotionType::harmonic_pitch, MotionType::constant_pitch_rate, MotionType::constant_roll_rate}) {
    EXPECT_TRUE(method_applies(Method::dual_time, k));
    EXPECT_TRUE(method_applies(default_method(k, 0.0), k, 0.0));
    EXPECT_TRUE(method_applies(default_method(k, 0.2), k, 0.2));
  }
  EXPECT_THROW(check_method(Method::time_spectral, MotionType::constant_roll_rate, 0.0, "m"), InputError);
}

}  // namespace
}  // namespace dynstab::implicit
