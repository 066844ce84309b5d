chuteflow_add_test(test_app app test_cli.cpp)
