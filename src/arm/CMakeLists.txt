gk_module(NAME arm SOURCES kinematics.cpp servo.cpp controller.cpp reach.cpp DEPS gk::common)
gk_test(NAME arm_test SOURCES test/kinematics_test.cpp test/servo_test.cpp test/controller_test.cpp test/reach_test.cpp DEPS gk::arm)
