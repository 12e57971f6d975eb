# SPDX-License-Identifier: Apache-2.0
# pkg-config files beside the CMake packages, from one template (cmake/pkgconfig.pc.in):
#   panonav.pc              libpanonav.a, C++20: `pkg-config --static --cflags --libs panonav`
#   panonav_firmware_if.pc  the freestanding C99 protocol library (no dependencies)
# Included from the root CMakeLists.txt after every add_subdirectory (it reads what libpanonav
# links), and from cmake/Packaging.cmake, which puts the files in libpanonav-dev; include_guard
# makes the second include a no-op.
#
# The files are written when they are installed, so their prefix is the one installed to
# (`cmake --install build --prefix P` gives prefix=P; the Debian packages' is /usr).
# Requires and Libs.private follow libpanonav's link libraries: each maps to a pkg-config
# module or flag below, and one that does not is a configure error, so that a new dependency
# cannot leave panonav.pc short of it.
include_guard(GLOBAL)
include(GNUInstallDirs)

set(panonav_pc_requires)
set(panonav_pc_modules)
set(panonav_pc_flags)
get_target_property(panonav_pc_links panonav LINK_LIBRARIES)
foreach(lib IN LISTS panonav_pc_links)
  # "::@(...)" and "::@" bracket the entries another directory's target_link_libraries added.
  if(lib MATCHES "^\\$<BUILD_INTERFACE:" OR lib MATCHES "^::@")
    continue()
  elseif(lib STREQUAL "panonav_firmware_if")
    list(APPEND panonav_pc_requires panonav_firmware_if)
  elseif(lib STREQUAL "PNG::PNG")
    list(APPEND panonav_pc_modules libpng)
  elseif(lib STREQUAL "JPEG::JPEG")
    list(APPEND panonav_pc_modules libjpeg)
  elseif(lib STREQUAL "PkgConfig::LIBCAMERA")
    list(APPEND panonav_pc_modules libcamera)
  elseif(lib STREQUAL "Threads::Threads")
    list(APPEND panonav_pc_flags -pthread)
  else()
    message(FATAL_ERROR "cmake/PkgConfig.cmake: libpanonav links '${lib}', which panonav.pc does "
                        "not name: add its pkg-config module or flag here")
  endif()
endforeach()
foreach(list panonav_pc_requires panonav_pc_modules panonav_pc_flags)
  list(REMOVE_DUPLICATES ${list})
endforeach()

# Relative install directories become ${prefix}/..., absolute ones stay as given.
foreach(kind LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${kind}}")
    set(panonav_pc_${kind} "${CMAKE_INSTALL_${kind}}")
  else()
    set(panonav_pc_${kind} "\${prefix}/${CMAKE_INSTALL_${kind}}")
  endif()
endforeach()

# panonav_pkgconfig(NAME DESCRIPTION REQUIRES REQUIRES_PRIVATE CFLAGS LIBS LIBS_PRIVATE): one
# file, configured at install time with the install prefix, installed in LIBDIR/pkgconfig.
function(panonav_pkgconfig name description requires requires_private cflags libs libs_private)
  set(out ${PROJECT_BINARY_DIR}/pkgconfig/${name}.pc)
  string(JOIN "\n" code
    "set(PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")"
    "set(PC_LIBDIR [[${panonav_pc_LIBDIR}]])"
    "set(PC_INCLUDEDIR [[${panonav_pc_INCLUDEDIR}]])"
    "set(PC_NAME [[${name}]])"
    "set(PC_DESCRIPTION [[${description}]])"
    "set(PC_VERSION [[${PROJECT_VERSION}]])"
    "set(PC_REQUIRES [[${requires}]])"
    "set(PC_REQUIRES_PRIVATE [[${requires_private}]])"
    "set(PC_CFLAGS [[${cflags}]])"
    "set(PC_LIBS [[${libs}]])"
    "set(PC_LIBS_PRIVATE [[${libs_private}]])"
    "configure_file([[${CMAKE_CURRENT_FUNCTION_LIST_DIR}/pkgconfig.pc.in]] [[${out}]] @ONLY)")
  install(CODE "${code}" COMPONENT dev)
  install(FILES ${out} DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endfunction()

list(JOIN panonav_pc_requires ", " requires)
list(JOIN panonav_pc_modules ", " requires_private)
list(JOIN panonav_pc_flags " " libs_private)
panonav_pkgconfig(panonav
  "FreDSNet inference and free-space sectors for a 360-degree camera (static library, C++20)"
  "${requires}" "${requires_private}" "-I\${includedir}" "-L\${libdir} -lpanonav"
  "${libs_private}")
panonav_pkgconfig(panonav_firmware_if
  "The panonav CAN protocol for the motor controller (freestanding C99)"
  "" "" "-I\${includedir}/panonav/firmware_if" "-L\${libdir} -lpanonav_firmware_if" "")
unset(requires)
unset(requires_private)
unset(libs_private)
