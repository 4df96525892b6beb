list(APPEND THORLX_SOURCES
  src/forces/tabulated_curve.cpp
  src/forces/tibia_compliance_spring.cpp
  src/forces/ankle_soft_stop.cpp
  src/forces/pulley_path.cpp
  src/forces/achilles_cable.cpp
  src/forces/pad_contact.cpp
  src/forces/tibia_skin.cpp
  src/forces/applied_joint_moment.cpp
  src/forces/joint_friction.cpp
  src/forces/joint_spring.cpp
  src/forces/learned_joint_law.cpp
  src/forces/soft_stop_deviation.cpp
  src/forces/host_loads.cpp)
