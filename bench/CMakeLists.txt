# benchmarks: speed charted against accuracy on the same runs
# (docs/performance/speed-accuracy.md).
add_executable(magfilt-bench-speed-accuracy speed_accuracy.cc)
target_include_directories(magfilt-bench-speed-accuracy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(magfilt-bench-speed-accuracy PRIVATE magfilt_io magfilt_core CLI11::CLI11)

# load test client of a running magfiltd (bench/load_test.sh, tests/e2e/load_short.sh).
add_executable(magfilt-load load_client.cc)
target_link_libraries(magfilt-load PRIVATE magfilt_io magfilt_grpc magfilt_address CLI11::CLI11)
