skuba_gtest(ssl_log_test SOURCES ssl_log_test.cpp LIBS skuba_ssl_log skuba_gc_fake_peer LABELS unit)
