# service tests: store, scene I/O, the gRPC service in-process, CLI commands.
add_executable(magfilt_service_tests store_test.cc io_test.cc service_test.cc
                                     cli_test.cc health_reflection_test.cc
                                     live_fanout_test.cc test_scenes.cc auth_test.cc
                                     failure_test.cc limits_test.cc store_readers_test.cc
                                     hostile_input_test.cc hostile_requests_test.cc
                                     slurm_executor_test.cc study_test.cc
                                     checkpoint_store_test.cc api_conventions_test.cc
                                     cache_explain_test.cc watch_render_test.cc
                                     compare_table_test.cc expected_end_test.cc vtk_test.cc
                                     snapshot_service_test.cc job_threads_test.cc
                                     checkpoint_interval_test.cc)
target_include_directories(magfilt_service_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(magfilt_service_tests PRIVATE magfilt_server magfilt_cli
                                                    nlohmann_json::nlohmann_json GTest::gtest
                                                    GTest::gtest_main)
# hostile_input_test.cc runs magfilt-sim on bad scene files.
add_dependencies(magfilt_service_tests magfilt-sim)
set_property(SOURCE hostile_input_test.cc APPEND PROPERTY COMPILE_DEFINITIONS
             MAGFILT_SIM_PATH="$<TARGET_FILE:magfilt-sim>")
gtest_discover_tests(magfilt_service_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# expected_end_test.cc reads the paper studies' committed results under scenes/.
set_property(SOURCE expected_end_test.cc APPEND PROPERTY COMPILE_DEFINITIONS
             MAGFILT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
