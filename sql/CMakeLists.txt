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
