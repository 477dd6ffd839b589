# SQL-level tests: scripts run through the sqlite3 shell against expected output.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
file(GLOB MOTION_SQL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.sql)
foreach(script ${MOTION_SQL_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME sql_${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_sql_test.py ${SQLITE3_SHELL}
                   $<TARGET_FILE:motion_extension> ${script})
  set_tests_properties(sql_${name} PROPERTIES LABELS sql)
endforeach()

# The extension loaded into Python's sqlite3, on synthetic clips and a corpus clip.
add_test(NAME sql_python_load
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/sql/python_load_test.py
                 $<TARGET_FILE:motion_extension> $<TARGET_FILE:motion> ${MOTION_CORPUS_DIR})
set_tests_properties(sql_python_load PROPERTIES LABELS sql TIMEOUT 900)

# The Node example (better-sqlite3), skipped (exit 77) until scripts/setup has
# installed Node.js and run `npm install` in examples/node; failed instead under
# CI (CI set to anything non-empty).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME sql_node_example
           COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/node/example.js $<TARGET_FILE:motion_extension>)
else()
  add_test(NAME sql_node_example
           COMMAND /usr/bin/python3 -c
                   "import os; print('skip: node not found (bash scripts/setup installs it)'); raise SystemExit(1 if os.environ.get('CI') else 77)")
endif()
set_tests_properties(sql_node_example PROPERTIES LABELS sql SKIP_RETURN_CODE 77)

# Under MOTION_SANITIZE the extension is built with ASan + UBSan, but the sqlite3 shell,
# python3 and node that load it are not: their tests preload g++'s sanitizer runtimes
# (ctest --preset sql-asan adds the ASAN_OPTIONS they need: no leak checking).
if(MOTION_SANITIZE AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(WARNING "MOTION_SANITIZE with ${CMAKE_CXX_COMPILER_ID}: the SQL tests preload g++'s runtimes only")
elseif(MOTION_SANITIZE)
  set(motion_sanitizer_runtimes "")
  foreach(runtime libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
                    OUTPUT_VARIABLE motion_runtime OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
    list(APPEND motion_sanitizer_runtimes "${motion_runtime}")
  endforeach()
  list(JOIN motion_sanitizer_runtimes ":" motion_sanitizer_runtimes)
  get_property(motion_sql_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${motion_sql_tests} PROPERTIES ENVIRONMENT "LD_PRELOAD=${motion_sanitizer_runtimes}")
endif()
