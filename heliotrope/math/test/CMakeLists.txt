heliotrope_test(angles_test angles_test.cc)
