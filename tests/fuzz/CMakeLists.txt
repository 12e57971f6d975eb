# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (PANONAV_BUILD_FUZZERS=ON, clang only). The code under test is compiled
# again here with coverage instrumentation and sanitizers: fuzzing uninstrumented objects
# would give libFuzzer no feedback from the parser it is meant to explore.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PANONAV_BUILD_FUZZERS needs clang and libFuzzer: configure with "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

# The root enables testing only with PANONAV_BUILD_TESTS; this makes
# `ctest --test-dir <build>/tests/fuzz` work either way.
enable_testing()

set(PANONAV_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)

# fuzz_<component>: the sources of panonav_<component>, instrumented for fuzzing.
function(panonav_fuzz_objects component)
  get_target_property(srcs panonav_${component} SOURCES)
  get_target_property(dir panonav_${component} SOURCE_DIR)
  set(paths)
  foreach(src IN LISTS srcs)
    if(IS_ABSOLUTE "${src}")
      list(APPEND paths "${src}")
    else()
      list(APPEND paths "${dir}/${src}")
    endif()
  endforeach()
  add_library(fuzz_${component} OBJECT ${paths})
  target_include_directories(fuzz_${component}
    PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${component} PRIVATE -fsanitize=fuzzer-no-link
                         ${PANONAV_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${component} PRIVATE panonav_warnings)
endfunction()

panonav_fuzz_objects(base)
panonav_fuzz_objects(model)

set(PANONAV_FUZZ_RUNS 20000 CACHE STRING "libFuzzer -runs for each fuzz test")
set(PANONAV_FUZZ_SECONDS 60 CACHE STRING "libFuzzer -max_total_time for each fuzz test")

# panonav_add_fuzzer(NAME SOURCE CORPUS [DICT]): the target, and a CTest test (label "fuzz")
# that runs it for a bounded time from the committed seeds, with the libFuzzer dictionary DICT
# (default safetensors.dict). New inputs go to a scratch corpus in the build tree, never into
# the source tree; crashes are written next to it.
function(panonav_add_fuzzer name source corpus)
  set(dict safetensors.dict)
  if(ARGC GREATER 3)
    set(dict ${ARGV3})
  endif()
  add_executable(${name} ${source} $<TARGET_OBJECTS:fuzz_model> $<TARGET_OBJECTS:fuzz_base>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include
                             ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${PANONAV_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${PANONAV_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE panonav_warnings Threads::Threads)

  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}.corpus)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name}
    COMMAND ${name} -runs=${PANONAV_FUZZ_RUNS} -max_total_time=${PANONAV_FUZZ_SECONDS}
            -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/${dict}
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}-
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # libFuzzer stops itself after max_total_time; the CTest limit only catches a hang.
  math(EXPR limit "${PANONAV_FUZZ_SECONDS} * 2 + 60")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${limit})
endfunction()

panonav_add_fuzzer(fuzz_safetensors fuzz_safetensors.cpp safetensors)
panonav_add_fuzzer(fuzz_json fuzz_json.cpp json)

# The CAN protocol decoder, assembler and motor guard (freestanding C from firmware_if/).
panonav_fuzz_objects(firmware_if_objects)
panonav_add_fuzzer(fuzz_can_decoder fuzz_can_decoder.cpp can)
target_sources(fuzz_can_decoder PRIVATE $<TARGET_OBJECTS:fuzz_firmware_if_objects>)
target_include_directories(fuzz_can_decoder PRIVATE ${PROJECT_SOURCE_DIR}/firmware_if)

# Regenerates the committed seeds: `make_seed_corpus tests/fuzz/corpus`.
add_executable(make_seed_corpus make_seed_corpus.cpp)
target_include_directories(make_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(make_seed_corpus PRIVATE panonav_model panonav_base panonav_warnings)

# The raw camera recording parser (platform/replay/recording_format.cpp).
panonav_fuzz_objects(camera_replay)
target_include_directories(fuzz_camera_replay PUBLIC ${PROJECT_SOURCE_DIR}/platform)
panonav_add_fuzzer(fuzz_recording fuzz_recording.cpp recording recording.dict)
target_sources(fuzz_recording PRIVATE $<TARGET_OBJECTS:fuzz_camera_replay>)
target_include_directories(fuzz_recording PRIVATE ${PROJECT_SOURCE_DIR}/platform)

# Regenerates the recording seeds: `make_recording_seeds tests/fuzz/corpus`.
add_executable(make_recording_seeds make_recording_seeds.cpp)
target_link_libraries(make_recording_seeds PRIVATE panonav_camera_replay panonav_base
                      panonav_warnings)

# The dual-fisheye calibration parser and the remap table built from what it accepts
# (src/vision/fisheye_*.cpp, compiled here with the fuzzer's instrumentation).
panonav_add_fuzzer(fuzz_fisheye_calibration fuzz_fisheye_calibration.cpp fisheye fisheye.dict)
target_sources(fuzz_fisheye_calibration PRIVATE
               ${PROJECT_SOURCE_DIR}/src/vision/fisheye_calibration.cpp
               ${PROJECT_SOURCE_DIR}/src/vision/fisheye_remap.cpp)

# The daemon's YAML configuration (src/app/daemon_config*.cpp, with the nav checks it calls).
# yaml-cpp itself is the system's, uninstrumented: the coverage that guides the fuzzer is that
# of our strict walk over the tree it builds.
find_package(yaml-cpp QUIET)
if(yaml-cpp_FOUND)
  panonav_add_fuzzer(fuzz_daemon_config fuzz_daemon_config.cpp daemon_config daemon_config.dict)
  target_sources(fuzz_daemon_config PRIVATE
                 ${PROJECT_SOURCE_DIR}/src/app/daemon_config.cpp
                 ${PROJECT_SOURCE_DIR}/src/app/daemon_config_numbers.cpp
                 ${PROJECT_SOURCE_DIR}/src/nav/free_space_options.cpp
                 ${PROJECT_SOURCE_DIR}/src/nav/free_space_keys.cpp
                 ${PROJECT_SOURCE_DIR}/src/nav/footprint.cpp)
  target_include_directories(fuzz_daemon_config PRIVATE ${PROJECT_SOURCE_DIR}/firmware_if)
  target_link_libraries(fuzz_daemon_config PRIVATE yaml-cpp)
endif()

# The PNG and JPEG file decoders (platform/codecs/*_codec.cpp) and the camera's MJPEG decoder
# with its arena memory manager (src/vision/mjpeg_decoder.cpp, jpeg_arena_memory.cpp), compiled
# here with the fuzzer's instrumentation. libpng and libjpeg-turbo are the system's,
# uninstrumented: the coverage that guides the fuzzer is our code's (limits, error paths, the
# arena), while the sanitizers check what we hand those libraries and what they hand back. The
# fuzzing-only define makes the PNG decoder ignore CRCs and zlib's checksum.
if(PANONAV_WITH_IMAGE_IO)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)
  add_library(fuzz_image_codecs OBJECT
    ${PROJECT_SOURCE_DIR}/platform/codecs/image_file.cpp
    ${PROJECT_SOURCE_DIR}/platform/codecs/png_codec.cpp
    ${PROJECT_SOURCE_DIR}/platform/codecs/jpeg_codec.cpp
    ${PROJECT_SOURCE_DIR}/src/vision/rgb_image.cpp
    ${PROJECT_SOURCE_DIR}/src/vision/mjpeg_decoder.cpp
    ${PROJECT_SOURCE_DIR}/src/vision/jpeg_arena_memory.cpp)
  target_include_directories(fuzz_image_codecs PUBLIC ${PROJECT_SOURCE_DIR}/include
                             ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/platform)
  target_compile_definitions(fuzz_image_codecs PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  target_compile_options(fuzz_image_codecs PRIVATE -fsanitize=fuzzer-no-link
                         ${PANONAV_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_image_codecs PRIVATE panonav_warnings PNG::PNG JPEG::JPEG)
  foreach(format png jpeg)
    panonav_add_fuzzer(fuzz_${format} fuzz_${format}.cpp ${format} ${format}.dict)
    target_sources(fuzz_${format} PRIVATE $<TARGET_OBJECTS:fuzz_image_codecs>)
    target_include_directories(fuzz_${format} PRIVATE ${PROJECT_SOURCE_DIR}/platform)
    target_link_libraries(fuzz_${format} PRIVATE PNG::PNG JPEG::JPEG)
  endforeach()
endif()
