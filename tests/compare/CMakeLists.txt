chuteflow_add_test(test_compare compare synthetic.cpp test_coarse_grain.cpp test_frame_froude.cpp test_compare_run.cpp test_contracts.cpp test_closure.cpp)
