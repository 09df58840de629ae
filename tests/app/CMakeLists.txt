dynstab_add_test(test_pipeline LABELS pipeline
  SOURCES test_pipeline.cpp test_sweep.cpp test_cases.cpp
  LIBS dynstab_app)
