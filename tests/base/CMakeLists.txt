panonav_add_test(base_test thread_pool_test.cpp LINK panonav_base)
