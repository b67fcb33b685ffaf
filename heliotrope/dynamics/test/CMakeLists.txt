heliotrope_test(rigid_body_test rigid_body_test.cc)
heliotrope_test(thrusters_test thrusters_test.cc)
heliotrope_test(gyro_test gyro_test.cc)
