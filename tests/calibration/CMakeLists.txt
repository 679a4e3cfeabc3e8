straw_add_test(test_calibration_statistics
  SOURCES test_response_surface.cpp test_design.cpp
  LIBS straw_calibration LABELS quick)
