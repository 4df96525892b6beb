list(APPEND THORLX_SOURCES
  src/validate/validation.cpp)
