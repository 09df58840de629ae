# The prescribed motions and the Fourier projection, against exact values.
dynstab_add_test(test_kinematics LABELS unit
  SOURCES test_kinematics.cpp
  LIBS dynstab::kinematics)
