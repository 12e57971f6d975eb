# SPDX-License-Identifier: Apache-2.0
# The Debian package (issue 19): included from the root CMakeLists.txt only with
# -DPANONAV_PACKAGE=ON, so that ordinary builds and `cmake --install` are unchanged.
# scripts/package.sh configures it (prefix /usr) and runs cpack; docs/USER_GUIDE.md, "Packages".
#
# Two packages (CPack DEB components), from what `cmake --install` installs and these extras:
#   panonav         the program, its data under /usr/share/panonav, and
#     /etc/panonav/panonav.yaml              conffile: config/panonav.yaml with an absolute model.path
#     /usr/lib/systemd/system/panonav.service  packaging/systemd/panonav.service (not enabled)
#     /usr/lib/sysusers.d/panonav.conf       the service user (packaging/systemd/panonav.sysusers)
#     /usr/share/doc/panonav/                README.md, docs/*.md and their figures, copyright
#   libpanonav-dev  /usr/include, the static libraries, the CMake package and panonav.pc
#                   (cmake/PkgConfig.cmake), /usr/share/doc/libpanonav-dev/copyright
# The install rules outside this file name no component, so all their files are staged as the
# component "Unspecified" (the panonav package); a CPack pre-build script then moves the
# library consumer's paths (panonav_pkg_dev_paths below) into libpanonav-dev's staging tree.
if(NOT PANONAV_BUILD_CLI)
  message(FATAL_ERROR "PANONAV_PACKAGE=ON needs PANONAV_BUILD_CLI=ON (the package is the program)")
endif()
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "PANONAV_PACKAGE=ON needs CMAKE_INSTALL_PREFIX=/usr "
                      "(the unit, the configuration and the program's data paths assume it)")
endif()

# Debian's multiarch layout: the static library, CMake and pkg-config files in /usr/lib/<triplet>
# (a cross build must ask for it: GNUInstallDirs picks it only when not cross-compiling).
if(CMAKE_LIBRARY_ARCHITECTURE AND NOT CMAKE_INSTALL_LIBDIR STREQUAL "lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  message(FATAL_ERROR "PANONAV_PACKAGE=ON needs CMAKE_INSTALL_LIBDIR=lib/${CMAKE_LIBRARY_ARCHITECTURE} "
                      "(Debian multiarch), not '${CMAKE_INSTALL_LIBDIR}'")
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

include(${CMAKE_CURRENT_LIST_DIR}/PkgConfig.cmake)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/libpanonav-dev COMPONENT dev)

# What libpanonav-dev holds, relative to the staging root (the prefix /usr is usr/ there). The
# pre-build script fails when a path matches nothing or the dev package would lack libpanonav.a,
# the CMake package or panonav.pc, so a moved install destination cannot go unnoticed.
set(panonav_pkg_dev_paths usr/${CMAKE_INSTALL_INCLUDEDIR} usr/${CMAKE_INSTALL_LIBDIR}/*.a
    usr/${CMAKE_INSTALL_LIBDIR}/cmake)
file(WRITE ${PROJECT_BINARY_DIR}/package/split-dev.cmake "
set(from \"\${CPACK_TEMPORARY_DIRECTORY}/Unspecified\")
set(to \"\${CPACK_TEMPORARY_DIRECTORY}/dev\")
foreach(pattern IN ITEMS ${panonav_pkg_dev_paths})
  file(GLOB paths RELATIVE \"\${from}\" \"\${from}/\${pattern}\")
  if(NOT paths)
    message(FATAL_ERROR \"split-dev.cmake: nothing staged at \${pattern} for libpanonav-dev\")
  endif()
  foreach(path IN LISTS paths)
    get_filename_component(dir \"\${to}/\${path}\" DIRECTORY)
    file(MAKE_DIRECTORY \"\${dir}\")
    file(RENAME \"\${from}/\${path}\" \"\${to}/\${path}\")
  endforeach()
endforeach()
foreach(need usr/${CMAKE_INSTALL_LIBDIR}/libpanonav.a usr/${CMAKE_INSTALL_LIBDIR}/cmake/panonav/panonavConfig.cmake
             usr/${CMAKE_INSTALL_LIBDIR}/pkgconfig/panonav.pc)
  if(NOT EXISTS \"\${to}/\${need}\")
    message(FATAL_ERROR \"split-dev.cmake: libpanonav-dev would lack /\${need}\")
  endif()
endforeach()
# Folders the move emptied (usr/lib/<triplet>) would be packaged as empty folders of panonav.
foreach(dir usr/${CMAKE_INSTALL_LIBDIR} usr/lib)
  file(GLOB left \"\${from}/\${dir}/*\")
  if(IS_DIRECTORY \"\${from}/\${dir}\" AND NOT left)
    file(REMOVE_RECURSE \"\${from}/\${dir}\")
  endif()
endforeach()
")
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_BINARY_DIR}/package/split-dev.cmake)

# libpanonav-dev's Depends: the -dev packages that ship the pkg-config modules panonav.pc
# requires (libpng, libjpeg), asked of dpkg for the target architecture's .pc files. They also
# hold the headers and libraries that find_package(panonav)'s find_dependency(PNG/JPEG) and a
# static link need; libpng-dev brings zlib1g-dev.
find_package(PkgConfig REQUIRED)
find_program(PANONAV_DPKG_QUERY dpkg-query REQUIRED)
set(panonav_pkg_dev_depends)
foreach(module IN LISTS panonav_pc_modules)
  execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --variable=pcfiledir ${module}
                  OUTPUT_VARIABLE pcdir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${pcdir}/${module}.pc)
    message(FATAL_ERROR "cmake/Packaging.cmake: pkg-config finds no ${module}.pc for this "
                        "architecture (panonav.pc requires it; install its -dev package)")
  endif()
  execute_process(COMMAND ${PANONAV_DPKG_QUERY} -S ${pcdir}/${module}.pc
                  OUTPUT_VARIABLE owner OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  string(REGEX MATCH "^([a-z0-9][a-z0-9+.-]*)(:[a-z0-9]+)?: " _ "${owner}")
  if(NOT rc EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "cmake/Packaging.cmake: no Debian package owns ${pcdir}/${module}.pc, "
                        "so libpanonav-dev's Depends cannot name it")
  endif()
  list(APPEND panonav_pkg_dev_depends ${CMAKE_MATCH_1})
endforeach()
list(REMOVE_DUPLICATES panonav_pkg_dev_depends)
list(JOIN panonav_pkg_dev_depends ", " panonav_pkg_dev_depends)

set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL Unspecified dev)
set(CPACK_PACKAGE_NAME panonav)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
# No CPACK_PACKAGE_DESCRIPTION_SUMMARY: CPack would put that one line first in both packages.
# Each description's first line is its package's summary; CPack indents the rest itself.
set(CPACK_DEBIAN_UNSPECIFIED_DESCRIPTION
    "360-degree camera free-space sectors to a motor controller over CAN
panonav reads a 360-degree camera (V4L2 or recorded frames), runs FreDSNet (depth and
semantic segmentation of one equirectangular panorama) in a fixed-memory inference core,
derives free-space sectors around the robot and sends them over SocketCAN.

This package holds the panonav program and daemon (systemd unit, not enabled), its demo
models and sample frames and the configuration in /etc/panonav. The library is in
libpanonav-dev.")
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "panonav inference and free-space library: static library and headers
The C++20 library behind the panonav program (FreDSNet inference in a fixed-memory core,
free-space sectors, camera and CAN interfaces), as libpanonav.a with its headers, and the
freestanding C99 motor-controller side of the CAN protocol (libpanonav_firmware_if.a).

Use it with find_package(panonav) (targets panonav::panonav, panonav::firmware_if) or
pkg-config (pkg-config --static --cflags --libs panonav).")
set(PANONAV_PACKAGE_MAINTAINER
    "panonav maintainers <maintainers@users.noreply.panonav.example>"
    CACHE STRING "Maintainer field of the Debian package")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${PANONAV_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_NAME panonav)
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libpanonav-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
if(NOT PANONAV_PACKAGE_ARCH)
  find_program(PANONAV_DPKG dpkg REQUIRED)
  execute_process(COMMAND ${PANONAV_DPKG} --print-architecture
                  OUTPUT_VARIABLE PANONAV_PACKAGE_ARCH OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${PANONAV_PACKAGE_ARCH})
set(CPACK_DEBIAN_UNSPECIFIED_FILE_NAME "panonav_${PROJECT_VERSION}_${PANONAV_PACKAGE_ARCH}.deb")
set(CPACK_DEBIAN_DEV_FILE_NAME "libpanonav-dev_${PROJECT_VERSION}_${PANONAV_PACKAGE_ARCH}.deb")
# panonav's Depends computed by dpkg-shlibdeps from what the program links (dpkg-dev; for a
# cross build scripts/package.sh sets DEB_HOST_ARCH, so it reads the target's libraries and
# runs <triplet>-objdump). libpanonav-dev holds no shared object: its Depends are above.
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "${panonav_pkg_dev_depends}")
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_CONTROL_EXTRA
    ${panonav_pkg_scripts}/postinst ${panonav_pkg_scripts}/prerm ${panonav_pkg_scripts}/postrm
    ${panonav_pkg_scripts}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
