# dynstab::kinematics — the one description of the prescribed motions (paper Chapter 3):
# α(t), φ(t), the body rates and their non-dimensional forms, and the Fourier projection
# of a uniformly sampled periodic signal. Used by the runs (solver) and by postproc alike.
dynstab_library(kinematics
  SOURCES src/kinematics.cpp
  PUBLIC dynstab::common)
