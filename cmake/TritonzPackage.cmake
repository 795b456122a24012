# `cmake --build build --target package`: the Debian package (build/tritonz_<version>_<arch>.deb).
# Binaries in /usr/bin, profiles in /usr/share/tritonz (where an installed binary looks first,
# services/common/src/shipped_files.cpp), configs and the environment file in /etc/tritonz
# (conffiles: an upgrade keeps the administrator's edits), the units in /usr/lib/systemd/system,
# and the system user from sysusers.d, made on install.
set(_services tritonz-propulsion tritonz-manipulation tritonz-sensing tritonz-video tritonz-gateway tritonz-sim tritonz-recorder)
install(TARGETS ${_services} tritonz tritonz-imaging tritonz-gamepad RUNTIME DESTINATION bin)
install(DIRECTORY deploy/profiles DESTINATION share/tritonz)
# Configs resolve the files they name (frame.yaml, scenarios/) beside themselves, so all go to /etc.
install(DIRECTORY deploy/config/ DESTINATION /etc/tritonz)
install(FILES deploy/systemd/tritonz.env deploy/firewall/tritonz.nft DESTINATION /etc/tritonz)
install(FILES deploy/systemd/tritonz.target deploy/systemd/nft-tritonz.service
  deploy/systemd/tritonz-propulsion.service deploy/systemd/tritonz-manipulation.service
  deploy/systemd/tritonz-sensing.service deploy/systemd/tritonz-video.service deploy/systemd/tritonz-gateway.service
  deploy/systemd/tritonz-sim.service deploy/systemd/tritonz-recorder.service deploy/systemd/tritonz-web.service
  DESTINATION lib/systemd/system)
install(DIRECTORY deploy/systemd/tritonz-.service.d DESTINATION lib/systemd/system)
install(FILES deploy/systemd/tritonz.sysusers DESTINATION lib/sysusers.d RENAME tritonz.conf)
install(FILES deploy/bash-completion/tritonz DESTINATION share/bash-completion/completions)
install(FILES README.md gateway/PROTOCOL.md DESTINATION share/doc/tritonz)
install(DIRECTORY docs/ DESTINATION share/doc/tritonz/docs)

# Every file the package puts under /etc, for dpkg's conffiles.
file(GLOB_RECURSE _configs RELATIVE ${CMAKE_SOURCE_DIR}/deploy/config ${CMAKE_SOURCE_DIR}/deploy/config/*)
set(_conffiles "/etc/tritonz/tritonz.env\n/etc/tritonz/tritonz.nft\n")
foreach(f IN LISTS _configs)
  string(APPEND _conffiles "/etc/tritonz/${f}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/debian/conffiles "${_conffiles}")
configure_file(deploy/debian/postinst ${CMAKE_BINARY_DIR}/debian/postinst COPYONLY)
configure_file(deploy/debian/prerm ${CMAKE_BINARY_DIR}/debian/prerm COPYONLY)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tritonz)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "TritonZ developers <tritonz@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "TritonZ ROV middleware: the vehicle's services over Fast DDS, under systemd")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Debug info stays in the build tree (a RelWithDebInfo build: 90 MB unstripped).
set(CPACK_STRIP_FILES ON)
# The shared libraries (Fast DDS, OpenCV, yaml-cpp, ...) from dpkg-shlibdeps; systemd for the
# units and systemd-sysusers; nftables for the firewall unit.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, nftables")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_BINARY_DIR}/debian/conffiles ${CMAKE_BINARY_DIR}/debian/postinst ${CMAKE_BINARY_DIR}/debian/prerm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
