dynstab_add_test(test_common LABELS unit
  SOURCES test_case_file.cpp test_manifest.cpp
  LIBS dynstab::common)
