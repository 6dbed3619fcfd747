gk_module(NAME arm SOURCES kinematics.cpp servo.cpp controller.cpp reach.cpp reach_learning.cpp DEPS gk::common)
gk_test(NAME arm_test SOURCES test/kinematics_test.cpp test/servo_test.cpp test/controller_test.cpp test/reach_test.cpp test/reach_learning_test.cpp DEPS gk::arm)
