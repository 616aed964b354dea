include(GoogleTest)

# physics and numerics of the core: one executable, every file in tests/core/.
file(GLOB CORE_TEST_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc)
add_executable(magfilt_core_tests ${CORE_TEST_SRCS})
target_link_libraries(magfilt_core_tests PRIVATE magfilt_core GTest::gtest_main)
target_compile_options(magfilt_core_tests PRIVATE -O2)
target_compile_definitions(magfilt_core_tests PRIVATE MAGFILT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(magfilt_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# docs/scenes.md is generated from scene.proto: the test fails when it is out of date or a
# scene field has no comment or a number no unit (regenerate with docs/make_scenes.sh).
add_test(NAME docs.scenes_md
         COMMAND magfilt-scene-docs ${PROJECT_BINARY_DIR}/proto/gen/scene.desc --check
                 ${PROJECT_SOURCE_DIR}/docs/scenes.md)
# and that check cannot pass a scene field without a comment (scene.proto with one removed).
add_test(NAME docs.scenes_md_undocumented_field
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_undocumented_field.sh
                 $<TARGET_FILE:protobuf::protoc> ${PROJECT_SOURCE_DIR}/proto
                 $<TARGET_FILE:magfilt-scene-docs>)

# every relative link and #anchor in README.md and docs/**/*.md resolves (GitHub's anchor
# rules), and the checker reports the broken links of a tree made to hold some.
add_test(NAME docs.links COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_doc_links.py
                                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.links_checker_finds_broken
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_doc_links.py --self-test)

# the style: the files tools/format_check.sh lists are as clang-format writes them.
add_test(NAME style.format_check COMMAND bash ${PROJECT_SOURCE_DIR}/tools/format_check.sh)

# service, store, CLI and end-to-end tests live in tests/service/ and tests/e2e/; a missing
# suite is a configure error, never a silently smaller test run.
add_subdirectory(service)
add_subdirectory(e2e)

# every test source must run: a *_test.cc that no test executable compiles, or an e2e
# script (other than *_lib.sh) without its ctest entry, is a configure error.
# cmake_dir: the CMake directory whose targets compile the sources of tests/<dir>.
function(require_all_test_sources dir cmake_dir)
  get_property(targets DIRECTORY ${cmake_dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(compiled)
  foreach(t IN LISTS targets)
    get_target_property(srcs ${t} SOURCES)
    foreach(s IN LISTS srcs)
      get_filename_component(n ${s} NAME)
      list(APPEND compiled ${n})
    endforeach()
  endforeach()
  file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  foreach(f IN LISTS found)
    get_filename_component(n ${f} NAME)
    if(NOT n IN_LIST compiled)
      message(FATAL_ERROR "tests/${dir}/${n} is in no test executable (add it to tests/${dir}/CMakeLists.txt)")
    endif()
  endforeach()
endfunction()
require_all_test_sources(core ${CMAKE_CURRENT_SOURCE_DIR})
require_all_test_sources(service service)

get_property(e2e_tests DIRECTORY e2e PROPERTY TESTS)
file(GLOB e2e_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh)
foreach(f IN LISTS e2e_scripts)
  get_filename_component(n ${f} NAME_WE)
  if(NOT n MATCHES "_lib$" AND NOT "e2e.${n}" IN_LIST e2e_tests)
    message(FATAL_ERROR "tests/e2e/${n}.sh has no ctest entry (add it to tests/e2e/CMakeLists.txt)")
  endif()
endforeach()

# a short fuzz run: builds tests/fuzz/ with clang (ASan + UBSan, build directory fuzz/ here)
# and fuzzes scene parsing, --set, validation and compile for 60 s from the repository's
# scenes; fails on any crash, hang or memory blow-up (tools/fuzz.sh for long runs).
# Skipped (77) without clang and its sanitizer runtime.
add_test(NAME fuzz.scene_short
         COMMAND env MAGFILT_FUZZ_BUILD_DIR=${PROJECT_BINARY_DIR}/fuzz
                 CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 bash ${PROJECT_SOURCE_DIR}/tools/fuzz.sh --ci 60)
set_tests_properties(fuzz.scene_short PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS fuzz)
