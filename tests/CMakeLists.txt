# Unit tests (GoogleTest). Every *_test.cc here is one test program; corpus
# tests read ../shared/corpus beside the checkout (see test_support.h).
set(MOTION_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "The shared motion corpus")
include(GoogleTest)
# Tests mirror the code: tests/codec/<stage>/, tests/extension/ (docs/architecture.md, "Tests").
file(GLOB_RECURSE MOTION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${MOTION_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/codec/src)
  # Tests reach into both sides of the codec (codec/src/core/encoder_side.h).
  target_compile_definitions(${name} PRIVATE MOTION_ENCODER_SIDE MOTION_CORPUS_DIR="${MOTION_CORPUS_DIR}" MOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE motion_codec motion_report motion_warnings GTest::gtest_main Threads::Threads)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Every public header compiles alone.
file(GLOB MOTION_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/codec/include/motion/*.h
     ${PROJECT_SOURCE_DIR}/report/include/motion/*.h)
set(header_sources)
foreach(h ${MOTION_PUBLIC_HEADERS})
  get_filename_component(hn ${h} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${hn}.cc)
  file(CONFIGURE OUTPUT ${out} CONTENT "#include \"motion/${hn}.h\"\n#include \"motion/${hn}.h\"\n")
  list(APPEND header_sources ${out})
endforeach()
add_library(motion_headers_alone OBJECT ${header_sources})
target_link_libraries(motion_headers_alone PRIVATE motion_codec motion_report motion_warnings)

# Command-line tests: stdout, stderr and exit codes (tests/cli/).
add_test(NAME cli COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_tests.py
         $<TARGET_FILE:motion> ${MOTION_CORPUS_DIR})
set_tests_properties(cli PROPERTIES LABELS cli)

# The command line's manners: --help, '-', -f, -q/-v, progress on a pty, exit statuses;
# the man page against the --help texts; the precision of BVH output (tests/cli/).
add_test(NAME cli_manners COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/manners_tests.py $<TARGET_FILE:motion>)
set_tests_properties(cli_manners PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli_man_page COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/man_page_test.py $<TARGET_FILE:motion>)
set_tests_properties(cli_man_page PROPERTIES LABELS cli)
add_test(NAME cli_precision COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/precision_tests.py
         $<TARGET_FILE:motion> ${MOTION_CORPUS_DIR})
set_tests_properties(cli_precision PROPERTIES LABELS cli TIMEOUT 600)

# The README's main job on the bundled default clips.
add_test(NAME main_job COMMAND motion demo ${CMAKE_BINARY_DIR}/demo-test)
set_tests_properties(main_job PROPERTIES LABELS cli)

# The motion_library tests (extension/library_*_test.cc) load the extension and count
# file reads with the CLI's counting VFS; tests/cli/library_cli_tests.py runs
# motion import / ls / export.
file(GLOB MOTION_LIBRARY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/extension/library_*_test.cc)
foreach(src ${MOTION_LIBRARY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion/library_counting_vfs.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion ${PROJECT_SOURCE_DIR}/extension)
  target_compile_definitions(${name} PRIVATE MOTION_EXTENSION_PATH="$<TARGET_FILE:motion_extension>"
                                             MOTION_CLI_PATH="$<TARGET_FILE:motion>")
  target_link_libraries(${name} PRIVATE PkgConfig::SQLITE3)
  add_dependencies(${name} motion_extension motion)
endforeach()
# The brute force of library_nearest_test reads the stored pose features with the extension's own reader.
target_sources(library_nearest_test PRIVATE ${PROJECT_SOURCE_DIR}/extension/pose_feature.cc
                                           ${PROJECT_SOURCE_DIR}/extension/pose_blob.cc)
add_test(NAME cli_library COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/library_cli_tests.py
         $<TARGET_FILE:motion> ${MOTION_CORPUS_DIR})
set_tests_properties(cli_library PROPERTIES LABELS cli)

# A replicated library (docs/cluster.md). cluster_client_test: the dqlite wire-protocol
# client against `motion node` processes on 127.0.0.1 (suites ClusterClient*, left out of
# the asan stage, which runs no node).
target_sources(cluster_client_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion/cluster_wire.cc
                                           ${PROJECT_SOURCE_DIR}/tools/motion/cluster_client.cc)
target_include_directories(cluster_client_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion)
target_compile_definitions(cluster_client_test PRIVATE MOTION_CLI_PATH="$<TARGET_FILE:motion>")
add_dependencies(cluster_client_test motion motion_extension)
# cluster_wire_test: the wire format alone (no node; runs in the asan stage too).
target_sources(cluster_wire_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion/cluster_wire.cc)
target_include_directories(cluster_wire_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/motion)

# motion node, --cluster import / ls / export and go-dqlite's dqlite shell; the faults
# (a leader SIGKILLed mid-import, a follower killed and rejoining, a minority refusing
# writes) on a 3-node cluster importing part of bandai1 (skipped, 77, without the corpus;
# failed under CI). Label cluster: the release stage runs them, the asan stage does not.
add_test(NAME cluster_node COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/node_tests.py
         $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension>)
set_tests_properties(cluster_node PROPERTIES LABELS cluster TIMEOUT 300)
add_test(NAME cluster_faults COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/fault_tests.py
         $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension> ${MOTION_CORPUS_DIR})
set_tests_properties(cluster_faults PROPERTIES LABELS cluster TIMEOUT 400 SKIP_RETURN_CODE 77)

# motion thumbnail and motion serve (docs/viewer.md): PNGs kept in build/viewer-artifacts/.
add_test(NAME cli_viewer COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/viewer_tests.py
         $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension> ${CMAKE_BINARY_DIR}/viewer-artifacts)
set_tests_properties(cli_viewer PROPERTIES LABELS cli)
# The page in headless Chromium (puppeteer-core from tests/browser/): the screenshot is
# build/viewer-artifacts/viewer.png. Skipped (77) without Chromium, failed so under CI.
add_test(NAME browser_viewer COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/viewer_browser_tests.py
         $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension> ${CMAKE_BINARY_DIR}/viewer-artifacts)
set_tests_properties(browser_viewer PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

# Concurrency and crash safety of the library (docs/reliability.md, "Concurrency"): one
# `motion import` writer and four reader processes for 60 s, then SIGKILLs mid-import and
# resumes. Skipped (77) without the corpus, failed without it under CI (CI set to anything).
add_test(NAME cli_concurrency COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/concurrency_tests.py
         $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension> ${MOTION_CORPUS_DIR})
set_tests_properties(cli_concurrency PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)

add_subdirectory(architecture)
add_subdirectory(install)

# The second decoder, written from docs/format.md alone (tools/reference/):
# every golden stream decodes to MANIFEST's hashes, of format version 1 and of version 2.
add_test(NAME reference_decoder_golden COMMAND sh ${PROJECT_SOURCE_DIR}/tools/reference/run_golden.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/data/golden)
add_test(NAME reference_decoder_golden_v2 COMMAND sh ${PROJECT_SOURCE_DIR}/tools/reference/run_golden.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/data/golden/v2)
# What it does not read (a quality layer) it reports unsupported, and it refuses bad coder ids.
add_test(NAME reference_decoder_refuses_unread_keys COMMAND /usr/bin/python3
         ${PROJECT_SOURCE_DIR}/tools/reference/check_refusals.py ${CMAKE_CURRENT_SOURCE_DIR}/data/golden/v2)
set_tests_properties(reference_decoder_golden reference_decoder_golden_v2 reference_decoder_refuses_unread_keys
                     PROPERTIES LABELS unit)

# Release builds only: under the sanitizers time and memory are not what the bounds are
# about, and the long clip the interrupt tests make takes minutes.
if(NOT MOTION_SANITIZE)
  # The hostile-input suite (tests/hostile/, docs/reliability.md "The hostile-input suite"):
  # every entry point on crafted inputs, time and peak RSS per (input + output) byte against
  # the documented bounds. measured_run forks the measured processes.
  add_executable(hostile_measured_run ${CMAKE_CURRENT_SOURCE_DIR}/hostile/measured_run.cc)
  target_link_libraries(hostile_measured_run PRIVATE motion_warnings)
  set_target_properties(hostile_measured_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  find_program(SQLITE3_SHELL sqlite3 REQUIRED)
  add_test(NAME cli_hostile COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.py
           $<TARGET_FILE:motion> $<TARGET_FILE:motion_extension> ${SQLITE3_SHELL} $<TARGET_FILE:hostile_measured_run>)
  set_tests_properties(cli_hostile PROPERTIES LABELS cli TIMEOUT 600)

  # Interrupts (docs/reliability.md, "What interrupts what"): Connection.interrupt() from a
  # timer thread, and SIGINT, stop long calls within seconds.
  add_test(NAME sql_interrupt COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sql/interrupt_test.py
           $<TARGET_FILE:motion_extension> $<TARGET_FILE:motion>)
  set_tests_properties(sql_interrupt PROPERTIES LABELS sql TIMEOUT 300)
  add_test(NAME cli_interrupt COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt_tests.py
           $<TARGET_FILE:motion> ${MOTION_CORPUS_DIR})
  set_tests_properties(cli_interrupt PROPERTIES LABELS cli TIMEOUT 300)
endif()
