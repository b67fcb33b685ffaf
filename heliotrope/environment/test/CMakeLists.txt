heliotrope_test(orbit_test orbit_test.cc)
heliotrope_test(eclipse_test eclipse_test.cc)
