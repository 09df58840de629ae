# dynstab::kinematics — the one description of the prescribed motions (paper Chapter 3):
# α(t), φ(t), the body rates and their non-dimensional forms, and the Fourier projection
# of a uniformly sampled periodic signal. Used by the runs (solver) and by postproc alike.
add_library(dynstab_kinematics src/kinematics.cpp)
add_library(dynstab::kinematics ALIAS dynstab_kinematics)
target_include_directories(dynstab_kinematics PUBLIC include)
target_link_libraries(dynstab_kinematics PUBLIC dynstab::common PRIVATE dynstab_options)
