# server: magfiltd and the library the in-process service tests link.

# the job store (SQLite); no gRPC.
add_library(magfilt_store STATIC sqlite_db.cc store_schema.cc record_columns.cc job_store.cc
                                 job_store_executors.cc job_store_studies.cc job_store_requests.cc
                                 list_filter.cc job_store_cache.cc job_store_snapshots.cc job_store_checkpoints.cc
                                 backup.cc)
target_include_directories(magfilt_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(magfilt_store PUBLIC magfilt_io magfilt_version SQLite::SQLite3)

# the service: hub, worker pool, gRPC handlers, daemon assembly.
add_library(magfilt_server STATIC job_hub.cc job_runner.cc watch_reactor.cc snapshot_reactor.cc job_service.cc
                                  job_service_studies.cc job_service_data.cc
                                  job_service_explain.cc job_progress.cc job_threads.cc daemon.cc db_lock.cc auth.cc listen.cc
                                  executor.cc subprocess.cc slurm_executor.cc slurm_states.cc
                                  slurm_import.cc bad_request.cc page_token.cc)
target_link_libraries(magfilt_server PUBLIC magfilt_store magfilt_grpc magfilt_core magfilt_address
                                            gRPC::grpc++_reflection spdlog::spdlog
                                            Threads::Threads)

add_executable(magfiltd magfiltd_main.cc)
target_link_libraries(magfiltd PRIVATE magfilt_server CLI11::CLI11)
