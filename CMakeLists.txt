cmake_minimum_required(VERSION 3.25)
project(magfilt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# -ffp-contract=off: no fused multiply-add reassociation, so results do not depend on
# what the compiler chose to fuse (determinism across builds of the same code).
add_compile_options(-Wall -Wextra -ffp-contract=off)

# MAGFILT_FUZZ=ON (clang only, a build directory of its own: tools/fuzz.sh): every target is
# compiled with libFuzzer coverage, AddressSanitizer and UndefinedBehaviorSanitizer, and
# tests/fuzz/ adds the harnesses. Build only the harness target there.
option(MAGFILT_FUZZ "build the libFuzzer harnesses of tests/fuzz/ (clang)" OFF)
if(MAGFILT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAGFILT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # -O1: the sanitizers' usual level, and a third of the compile time of the core's -O3
  set(CMAKE_CXX_FLAGS_RELEASE "-O1")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_subdirectory(version)
add_subdirectory(proto)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(bench)
add_subdirectory(tools)

# cmake --install BUILD [--prefix P]: the three programs, bash completion, example scenes
include(GNUInstallDirs)
install(TARGETS magfilt magfiltd magfilt-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES deploy/magfilt.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME magfilt)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/magfilt/scenes
        FILES_MATCHING PATTERN "*.json")
install(FILES deploy/magfiltd.service deploy/magfiltd.toml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/magfilt/deploy)

enable_testing()
if(MAGFILT_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(tests)
endif()
