# Install rules (docs/install.md): cmake --install build --prefix P puts
#   bin/motion                          the command line
#   lib/motion.so                       the SQLite extension (MOTION_INSTALL_EXTENSIONDIR;
#                                       `motion import`/`export` look for <bin>/../lib/motion.so)
#   LIBDIR/libmotion_codec.so.*, .a     the codec library, shared and static
#   include/motion/*.h                  its public headers
#   LIBDIR/cmake/motion/                find_package(motion): motion::codec, motion::codec_static
#   LIBDIR/pkgconfig/motion.pc          pkg-config motion
#   share/doc/sqlite-motion/, share/man/man1/motion.1
#   share/motion/plot_rd.py             `motion bench plot` finds it at <bin>/../share/motion/
# GNUInstallDirs: included by the top-level CMakeLists.txt, before the targets.
include(CMakePackageConfigHelpers)
set(MOTION_INSTALL_EXTENSIONDIR lib CACHE STRING
    "Where motion.so goes, relative to the prefix; the motion command finds it at <bin>/../lib/motion.so")
set(MOTION_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/motion)

install(TARGETS motion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot/plot_rd.py DESTINATION ${CMAKE_INSTALL_DATADIR}/motion
        COMPONENT runtime)
install(TARGETS motion_extension LIBRARY DESTINATION ${MOTION_INSTALL_EXTENSIONDIR} COMPONENT runtime)
install(TARGETS motion_codec_shared motion_codec_static EXPORT motionTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/codec/include/motion DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT development FILES_MATCHING PATTERN "*.h")

# find_package(motion): the exported targets and the dependencies their interfaces name.
install(EXPORT motionTargets NAMESPACE motion:: DESTINATION ${MOTION_INSTALL_CMAKEDIR} COMPONENT development)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/motionConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/motionConfig.cmake INSTALL_DESTINATION ${MOTION_INSTALL_CMAKEDIR})
# 0.x: a new minor version may change the API (and the SONAME, libmotion_codec.so.0.1).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/motionConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/motionConfig.cmake ${CMAKE_BINARY_DIR}/package/motionConfigVersion.cmake
        DESTINATION ${MOTION_INSTALL_CMAKEDIR} COMPONENT development)

# pkg-config motion (paths relative to the pc file, so that the prefix can move).
file(RELATIVE_PATH MOTION_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${CMAKE_CURRENT_LIST_DIR}/motion.pc.in ${CMAKE_BINARY_DIR}/package/motion.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/motion.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)

# The docs, and the man page once there is one (docs/man/motion.1).
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime
        PATTERN man EXCLUDE)
if(EXISTS ${PROJECT_SOURCE_DIR}/docs/man/motion.1)
  install(FILES ${PROJECT_SOURCE_DIR}/docs/man/motion.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
endif()
