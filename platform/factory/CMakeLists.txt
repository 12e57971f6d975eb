# SPDX-License-Identifier: Apache-2.0
# The backends' factories (panonav/cameras.hpp, panonav/can_buses.hpp): the one place that knows
# every camera and CAN backend, so the daemon and an embedding program open them alike.
panonav_add_component(factory camera_factory.cpp can_bus_factory.cpp)
target_include_directories(panonav_factory PUBLIC ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_factory PUBLIC panonav_firmware_if)
if(TARGET panonav_libcamera)
  target_compile_definitions(panonav_factory PRIVATE PANONAV_HAVE_LIBCAMERA)
  target_link_libraries(panonav_factory PRIVATE panonav_libcamera)
  # The library carries the backend, and its users then link libcamera too.
  target_sources(panonav PRIVATE $<TARGET_OBJECTS:panonav_libcamera>)
  target_link_libraries(panonav PRIVATE PkgConfig::LIBCAMERA)
endif()
