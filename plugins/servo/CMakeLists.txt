# graspd.controller.cga_servo: the visual-servo controller of the paper's sec. 9 (eq. 59 on the
# differential kinematics of eq. 40). servo_law.cpp is also compiled into its tests and bench.
graspd_plugin_module(graspd_controller_cga_servo
  SOURCES cga_servo_controller.cpp servo_law.cpp
  DEPS graspd_hand)
