dynstab_add_test(test_motion_kinematics LABELS unit
  SOURCES test_quaternion.cpp test_motion.cpp
  LIBS dynstab::motion)
