# Tests of server/hand. The oracle test reads ../shared/oracle (or GRASPD_ORACLE_DIR).
graspd_test(hand_kinematics_oracle_test
  SOURCES kinematics_oracle_test.cpp
  DEPS graspd_hand
  LABELS oracle)
graspd_test(hand_test
  SOURCES barrett_hand_model_test.cpp drivetrain_test.cpp target_pose_test.cpp alignment_test.cpp
          sincos_test.cpp
  DEPS graspd_hand)
# Its own binary: it replaces the global operator new to count allocations.
graspd_test(hand_kinematics_test
  SOURCES kinematics_test.cpp
  DEPS graspd_hand)
