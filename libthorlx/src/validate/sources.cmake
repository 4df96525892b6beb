list(APPEND THORLX_SOURCES
  src/validate/certification.cpp
  src/validate/validation.cpp)
