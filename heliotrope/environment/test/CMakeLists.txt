heliotrope_test(time_scales_test time_scales_test.cc)
heliotrope_test(ephemeris_test ephemeris_test.cc)
heliotrope_test(orbit_test orbit_test.cc)
heliotrope_test(eclipse_test eclipse_test.cc)
