panonav_add_component(base status.cpp thread_pool.cpp aligned_buffer.cpp pixel_format.cpp file_io.cpp)
