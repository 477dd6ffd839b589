# build/lib/motion.so: `.load build/lib/motion` in the sqlite3 shell.
file(GLOB MOTION_EXTENSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(motion_extension MODULE ${MOTION_EXTENSION_SOURCES})
set_target_properties(motion_extension PROPERTIES OUTPUT_NAME motion PREFIX "")
target_include_directories(motion_extension PRIVATE ${SQLITE3_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motion_extension PRIVATE motion_codec motion_report motion_warnings)
# The codec's public API has default visibility (motion/export.h) for libmotion_codec.so,
# and so do the template instantiations over its types; here all of it stays inside: the
# extension exports sqlite3_motion_init and nothing else, so that it never interposes on
# (or is interposed by) a libmotion_codec.so or another extension in the same process.
target_link_options(motion_extension PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
set_target_properties(motion_extension PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
