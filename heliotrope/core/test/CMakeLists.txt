heliotrope_test(parallel_test parallel_test.cc)
