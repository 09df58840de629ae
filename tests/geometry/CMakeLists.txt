dynstab_add_test(test_geometry LABELS unit
  SOURCES test_config.cpp test_shape.cpp
  LIBS dynstab::geometry)
