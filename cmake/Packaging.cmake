# SPDX-License-Identifier: Apache-2.0
# The Debian package (issue 19): included from the root CMakeLists.txt only with
# -DPANONAV_PACKAGE=ON, so that ordinary builds and `cmake --install` are unchanged.
# scripts/package.sh configures it (prefix /usr) and runs cpack; docs/USER_GUIDE.md, "Packages".
#
# On top of what `cmake --install` installs (the program, its data under share/panonav, the
# static library, headers and CMake package files), the package carries:
#   /etc/panonav/panonav.yaml              conffile: config/panonav.yaml with an absolute model.path
#   /usr/lib/systemd/system/panonav.service  packaging/systemd/panonav.service (not enabled)
#   /usr/lib/sysusers.d/panonav.conf       the service user (packaging/systemd/panonav.sysusers)
#   /usr/share/doc/panonav/                README.md, docs/*.md and their figures, copyright
if(NOT PANONAV_BUILD_CLI)
  message(FATAL_ERROR "PANONAV_PACKAGE=ON needs PANONAV_BUILD_CLI=ON (the package is the program)")
endif()
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "PANONAV_PACKAGE=ON needs CMAKE_INSTALL_PREFIX=/usr "
                      "(the unit, the configuration and the program's data paths assume it)")
endif()

# /etc/panonav/panonav.yaml, generated from config/panonav.yaml at configure time: the same file
# with the relative model path made absolute (the installed data directory). No second copy to
# keep in step by hand; a change to config/panonav.yaml reconfigures.
set(panonav_pkg_datadir ${CMAKE_INSTALL_FULL_DATADIR}/panonav)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/panonav.yaml)
file(READ ${PROJECT_SOURCE_DIR}/config/panonav.yaml panonav_pkg_yaml)
# model.path is the one relative path in the file: "  path: models/<file>" in the model: block
# (its lines are the indented ones after "model:").
string(REGEX MATCH "\nmodel:[^\n]*\n(  [^\n]*\n)*  path: models/[^ \n]+" panonav_pkg_match
       "${panonav_pkg_yaml}")
if(NOT panonav_pkg_match)
  message(FATAL_ERROR "cmake/Packaging.cmake: no 'model:' block with 'path: models/...' in "
                      "config/panonav.yaml to make absolute for /etc/panonav/panonav.yaml")
endif()
string(REGEX REPLACE "  path: models/" "  path: ${panonav_pkg_datadir}/models/" panonav_pkg_new
       "${panonav_pkg_match}")
string(REPLACE "${panonav_pkg_match}" "${panonav_pkg_new}" panonav_pkg_yaml "${panonav_pkg_yaml}")
# The model the path names must be one the package installs (src/app/CMakeLists.txt).
string(REGEX MATCH "  path: ${panonav_pkg_datadir}/models/([^ \n]+)" _ "${panonav_pkg_yaml}")
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/models/${CMAKE_MATCH_1})
  message(FATAL_ERROR "config/panonav.yaml's model.path names models/${CMAKE_MATCH_1}, "
                      "which is not in models/")
endif()
string(REPLACE "(`panonav run --config config/panonav.yaml`)"
       "(`panonav run --config /etc/panonav/panonav.yaml`)" panonav_pkg_yaml "${panonav_pkg_yaml}")
string(REGEX REPLACE "^(# SPDX-License-Identifier: [^\n]*\n)"
       "\\1# Installed by the panonav package from config/panonav.yaml, model.path made absolute.\n# A conffile: your edits survive upgrades (dpkg asks when the packaged file changed too).\n"
       panonav_pkg_yaml "${panonav_pkg_yaml}")
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/package/etc/panonav.yaml CONTENT "${panonav_pkg_yaml}")

# An absolute destination (/etc, not /usr/etc): cpack stages it; a plain `cmake --install` of
# this build without DESTDIR would write the real /etc, so install the package instead.
install(FILES ${PROJECT_BINARY_DIR}/package/etc/panonav.yaml
        DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/panonav)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/panonav.service
        DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/panonav.sysusers
        DESTINATION lib/sysusers.d RENAME panonav.conf)
file(GLOB panonav_pkg_docs ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${panonav_pkg_docs}
              ${PROJECT_SOURCE_DIR}/packaging/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/figures DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The maintainer scripts: sysusers on configure, stop on remove, daemon-reload; no enable/start.
set(panonav_pkg_scripts ${PROJECT_BINARY_DIR}/package/control)
foreach(script postinst prerm postrm)
  file(COPY ${PROJECT_SOURCE_DIR}/packaging/debian/${script} DESTINATION ${panonav_pkg_scripts}
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endforeach()
file(WRITE ${panonav_pkg_scripts}/conffiles "${CMAKE_INSTALL_FULL_SYSCONFDIR}/panonav/panonav.yaml\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME panonav)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "360-degree camera free-space sectors to a motor controller over CAN")
# CPack puts the summary first and indents these lines itself.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "panonav reads a 360-degree camera (V4L2 or recorded frames), runs FreDSNet (depth and
semantic segmentation of one equirectangular panorama) in a fixed-memory inference core,
derives free-space sectors around the robot and sends them over SocketCAN.

This package holds the panonav program and daemon (systemd unit, not enabled), its demo
models and sample frames, the configuration in /etc/panonav, and the static library,
headers and CMake package for find_package(panonav).")
set(PANONAV_PACKAGE_MAINTAINER
    "panonav maintainers <maintainers@users.noreply.panonav.example>"
    CACHE STRING "Maintainer field of the Debian package")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${PANONAV_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
if(NOT PANONAV_PACKAGE_ARCH)
  find_program(PANONAV_DPKG dpkg REQUIRED)
  execute_process(COMMAND ${PANONAV_DPKG} --print-architecture
                  OUTPUT_VARIABLE PANONAV_PACKAGE_ARCH OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${PANONAV_PACKAGE_ARCH})
set(CPACK_DEBIAN_FILE_NAME "panonav_${PROJECT_VERSION}_${PANONAV_PACKAGE_ARCH}.deb")
# Depends computed by dpkg-shlibdeps from what the program links (dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${panonav_pkg_scripts}/postinst ${panonav_pkg_scripts}/prerm ${panonav_pkg_scripts}/postrm
    ${panonav_pkg_scripts}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
