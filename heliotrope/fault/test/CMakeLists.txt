heliotrope_test(fault_test fault_test.cc)
