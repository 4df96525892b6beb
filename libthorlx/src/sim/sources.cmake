list(APPEND THORLX_SOURCES
  src/sim/energy_ledger.cpp
  src/sim/leg.cpp
  src/sim/force_builder.cpp
  src/sim/effect_plugin_loader.cpp
  src/sim/leg_quantities.cpp
  src/sim/solver_options.cpp
  src/sim/scenario_file.cpp
  src/sim/channel_table.cpp
  src/sim/simulation.cpp
  src/sim/dense_output.cpp
  src/sim/sensor_dynamics.cpp
  src/sim/synthetic_measurement.cpp
  src/sim/knee_motion_prescription.cpp
  src/sim/host_knee_mount.cpp)
