# Install rules and the Debian package (issue 6, item 3).
#
#   cmake --build --preset release
#   cpack -G DEB --config build/release/CPackConfig.cmake -B build/release/package
#
# gives roadside-tracker_<version>_<arch>.deb for the host architecture
# (dpkg --print-architecture). A cross build (tools/arm64/toolchain.cmake)
# packages for its target architecture, and its Depends come from
# tools/arm64/check-deb.sh (dpkg-shlibdeps cannot search a sysroot).
include(GNUInstallDirs)

# --- programs -------------------------------------------------------------------
set(RT_INSTALLED_PROGRAMS roadside-tracker roadside-echo roadside-sim roadside-eval
                          roadside-view roadside-decode roadside-calibrate roadside-bench)
install(TARGETS ${RT_INSTALLED_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# --- service, configuration, interface, docs ------------------------------------
# Debian's systemd looks in /lib/systemd/system for package units (not /usr/lib
# on bookworm; the merged-/usr symlink makes both work on newer releases).
install(FILES ${PROJECT_SOURCE_DIR}/systemd/roadside-tracker.service
        DESTINATION /lib/systemd/system)

# The default config becomes /etc/roadside-tracker/roadside-tracker.yaml, a
# conffile: an upgrade keeps the operator's edits (dpkg asks when both changed).
install(FILES ${PROJECT_SOURCE_DIR}/config/default.yaml DESTINATION /etc/roadside-tracker RENAME roadside-tracker.yaml)
set(RT_CONFFILES "/etc/roadside-tracker/roadside-tracker.yaml\n")

install(FILES ${PROJECT_SOURCE_DIR}/idl/roadside.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/roadside-tracker)
install(FILES ${PROJECT_SOURCE_DIR}/tools/security/make-test-pki.sh
        DESTINATION ${CMAKE_INSTALL_DATADIR}/roadside-tracker/security
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
file(GLOB RT_SECURITY_TEMPLATES ${PROJECT_SOURCE_DIR}/tools/security/*.xml)
install(FILES ${RT_SECURITY_TEMPLATES} DESTINATION ${CMAKE_INSTALL_DATADIR}/roadside-tracker/security)

set(RT_DOCDIR ${CMAKE_INSTALL_DATADIR}/doc/roadside-tracker)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${RT_DOCDIR})
file(GLOB RT_EXTRA_DOCS ${PROJECT_SOURCE_DIR}/LICENSE* ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${RT_EXTRA_DOCS} ${PROJECT_SOURCE_DIR}/tools/packaging/copyright DESTINATION ${RT_DOCDIR})
file(GLOB RT_EXAMPLE_CONFIGS ${PROJECT_SOURCE_DIR}/config/*.yaml
                              ${PROJECT_SOURCE_DIR}/tools/packaging/examples/*)
install(FILES ${RT_EXAMPLE_CONFIGS} DESTINATION ${RT_DOCDIR}/examples)

# --- the .deb ------------------------------------------------------------------------
set(CPACK_PACKAGE_NAME roadside-tracker)
set(CPACK_PACKAGE_VENDOR "roadside-tracker developers")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Roadside lidar tracking daemon publishing over DDS")
set(CPACK_PACKAGE_DESCRIPTION
"roadside-tracker turns one roadside lidar into a live list of tracked traffic
participants (pedestrians, cyclists, vehicles) with positions, velocities,
boxes and classes, published over Cyclone DDS. It runs as a hardened systemd
service (Type=notify with a watchdog) and includes tools to subscribe, replay,
simulate and evaluate.")
set(CPACK_PACKAGE_CONTACT "roadside-tracker developers <roadside-tracker@users.noreply.github.com>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)          # the RelWithDebInfo binaries without their debug info
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # name_version_arch.deb
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/roadside-tracker/roadside-tracker")
# Runtime library packages (libddsc0debian, libspdlog1.10, libyaml-cpp0.7, ...),
# found by dpkg-shlibdeps from the binaries' NEEDED entries: never the -dev ones.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# No dependency on systemd: the container image installs this package without
# an init system. On a host, the unit needs systemd >= 247 (ProtectProc=).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "systemd (>= 247), cyclonedds-tools, openssl")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  endif()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)  # cpack -D CPACK_DEBIAN_PACKAGE_DEPENDS=... (check-deb.sh)
endif()

set(RT_DEBIAN_DIR ${PROJECT_BINARY_DIR}/debian-control)
file(MAKE_DIRECTORY ${RT_DEBIAN_DIR})
file(WRITE ${RT_DEBIAN_DIR}/conffiles "${RT_CONFFILES}")
foreach(script postinst prerm postrm)
  configure_file(${PROJECT_SOURCE_DIR}/tools/packaging/${script} ${RT_DEBIAN_DIR}/${script}
                 COPYONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
                 GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${RT_DEBIAN_DIR}/conffiles ${RT_DEBIAN_DIR}/postinst ${RT_DEBIAN_DIR}/prerm ${RT_DEBIAN_DIR}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

include(CPack)
