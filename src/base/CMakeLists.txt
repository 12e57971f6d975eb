target_sources(panonav PRIVATE status.cpp thread_pool.cpp aligned_buffer.cpp)
