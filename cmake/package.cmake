# cpack -G DEB in build/: sqlite-motion_<version>_<arch>.deb, with everything the install
# rules put under /usr (cmake/install.cmake, docs/install.md). Its Depends come from
# dpkg-shlibdeps on the binaries (libc6, libstdc++6, libgcc-s1, libsqlite3-0, libzstd1),
# and xz-utils below.
set(CPACK_PACKAGE_NAME sqlite-motion)
set(CPACK_PACKAGE_VENDOR "sqlite-motion")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Motion capture compression for SQLite: extension, codec library and command line")
set(CPACK_PACKAGE_DESCRIPTION
    "A loadable SQLite extension (motion.so) that stores, decodes and queries compressed motion capture \
clips; the motion command line; and the codec library (FKBC, IKBP, SPBLF, IBKF and DWT codecs after Li, \
Okuda and Takahashi 2008) as libmotion_codec.so and .a, with headers, a CMake package and a pkg-config file.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "sqlite-motion developers <sqlite-motion@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION database)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# And the programs motion runs, which dpkg-shlibdeps cannot see: xz for `motion demo`
# (the library's size against xz -9e) and `motion bench archive`, zstd for the latter.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "xz-utils")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "zstd")
# A shlibs file for libmotion_codec.so.0.1, and the ldconfig trigger that goes with it.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
# Building against the headers needs Eigen (and libzstd-dev for the static archive).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "sqlite3, libeigen3-dev, libzstd-dev, pkg-config, python3-matplotlib")
include(CPack)
