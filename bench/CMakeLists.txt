# Benchmarks: Google Benchmark programs and instruction-count reports (not tests).
add_subdirectory(host_ai)
add_subdirectory(sim)
add_subdirectory(vision)
add_subdirectory(fil)
add_subdirectory(soak)
