heliotrope_test(angles_test angles_test.cc)
heliotrope_test(random_test random_test.cc)
heliotrope_test(rotation_test rotation_test.cc)
heliotrope_test(roots_test roots_test.cc)
