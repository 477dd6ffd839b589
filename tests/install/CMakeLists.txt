# Installing and packaging (docs/install.md). Label install: the release stage runs them.
add_test(NAME install_tree COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py ${CMAKE_BINARY_DIR})
add_test(NAME install_deb_contents
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deb_contents_test.py ${CMAKE_BINARY_DIR})
add_test(NAME install_python_package
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_package_test.py ${CMAKE_BINARY_DIR}
                 $<TARGET_FILE:motion_extension>)
add_test(NAME install_node_package
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/node_package_test.py ${CMAKE_BINARY_DIR}
                 $<TARGET_FILE:motion_extension>)
set_tests_properties(install_tree install_deb_contents install_python_package install_node_package
                     PROPERTIES LABELS install SKIP_RETURN_CODE 77 TIMEOUT 900)
# cmake --install and cpack both read the build's install manifest: one at a time.
set_tests_properties(install_tree install_deb_contents PROPERTIES RESOURCE_LOCK motion_install)

# The .deb in a clean Debian 12 root (debootstrap; root or sudo; Debian's mirror): label deb,
# run by its own stage, bash scripts/test deb (ctest --preset deb), not by the release stage.
add_test(NAME install_deb_chroot
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deb_chroot_test.py ${CMAKE_BINARY_DIR})
set_tests_properties(install_deb_chroot PROPERTIES LABELS deb TIMEOUT 3600 RESOURCE_LOCK motion_install)
