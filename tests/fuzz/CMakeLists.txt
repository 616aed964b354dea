# libFuzzer harness over scene parsing, --set, validation and compile (MAGFILT_FUZZ=ON,
# clang only: tools/fuzz.sh builds it into build-fuzz/ and runs it). The whole tree of this
# build is compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); only this target links libFuzzer's main.
add_executable(magfilt_scene_fuzz scene_fuzz.cc)
target_link_libraries(magfilt_scene_fuzz PRIVATE magfilt_io magfilt_core)
target_link_options(magfilt_scene_fuzz PRIVATE -fsanitize=fuzzer)

# CreateJobRequest in the protobuf wire format -> the service's submission checks.
add_executable(magfilt_request_fuzz request_fuzz.cc)
target_link_libraries(magfilt_request_fuzz PRIVATE magfilt_io magfilt_core magfilt_grpc)
target_link_options(magfilt_request_fuzz PRIVATE -fsanitize=fuzzer)
