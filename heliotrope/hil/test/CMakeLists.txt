heliotrope_test(packets_test packets_test.cc)
heliotrope_test(split_test split_test.cc)
