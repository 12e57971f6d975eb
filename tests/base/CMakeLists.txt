panonav_add_test(base_test thread_pool_test.cpp pixel_format_test.cpp file_io_test.cpp LINK panonav_base)
