# SPDX-License-Identifier: Apache-2.0
# The photoreal generator's assets (docs/ASSETS.md): furniture models and textures read from the
# Debian packages sweethome3d-furniture, sweethome3d (its jar) and gimp-data. libzip reads the
# catalogues, which are zip files.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBZIP IMPORTED_TARGET libzip)
endif()
if(NOT TARGET PkgConfig::LIBZIP)
  message(FATAL_ERROR
    "PANONAV_WITH_PHOTOREAL needs libzip (pkg-config module 'libzip') to read the Sweet Home 3D "
    "catalogues: install libzip-dev (scripts/install-deps.sh) or configure with "
    "-DPANONAV_WITH_PHOTOREAL=OFF")
endif()

add_library(panonav_scenegen_assets STATIC
  zip_archive.cpp java_properties.cpp obj_model.cpp furniture_classes.cpp furniture_catalog.cpp
  furniture_model.cpp furniture_loader.cpp texture_resample.cpp gimp_pattern.cpp
  surface_textures.cpp asset_library.cpp)
# "assets/..." from the folder above; scene.hpp and triangle_scene.hpp from tools/scenegen;
# the codecs and their vision and base types from the project's trees.
target_include_directories(panonav_scenegen_assets
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
         ${PROJECT_SOURCE_DIR}/platform)
target_link_libraries(panonav_scenegen_assets
  PRIVATE panonav_warnings
  PUBLIC PkgConfig::LIBZIP panonav_codecs panonav_vision panonav_base)
target_compile_features(panonav_scenegen_assets PUBLIC cxx_std_20)
