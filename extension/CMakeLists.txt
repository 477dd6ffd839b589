# build/lib/motion.so: `.load build/lib/motion` in the sqlite3 shell.
add_library(motion_extension MODULE motion_extension.cc)
set_target_properties(motion_extension PROPERTIES OUTPUT_NAME motion PREFIX "")
target_include_directories(motion_extension PRIVATE ${SQLITE3_INCLUDE_DIRS})
target_link_libraries(motion_extension PRIVATE motion_codec motion_warnings)
