# build/lib/motion.so: `.load build/lib/motion` in the sqlite3 shell.
file(GLOB MOTION_EXTENSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(motion_extension MODULE ${MOTION_EXTENSION_SOURCES})
set_target_properties(motion_extension PROPERTIES OUTPUT_NAME motion PREFIX "")
target_include_directories(motion_extension PRIVATE ${SQLITE3_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motion_extension PRIVATE motion_codec motion_report motion_warnings)
