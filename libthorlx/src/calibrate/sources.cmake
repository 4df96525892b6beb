list(APPEND THORLX_SOURCES
  src/calibrate/calibration_parameter.cpp
  src/calibrate/model_file_writer.cpp
  src/calibrate/calibrator.cpp
  src/calibrate/crash_test_residual.cpp
  src/calibrate/measured_crash_test.cpp)
