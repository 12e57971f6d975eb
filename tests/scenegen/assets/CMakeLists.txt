# SPDX-License-Identifier: Apache-2.0
# The asset library's tests: fixtures are made at run time (zips with libzip, PNGs with the
# codec); installed_assets_test.cpp reads the real catalogues and fails where they are absent.
panonav_add_test(scenegen_assets_test zip_archive_test.cpp java_properties_test.cpp
                 obj_model_test.cpp furniture_loader_test.cpp furniture_classes_test.cpp
                 textures_test.cpp asset_library_test.cpp installed_assets_test.cpp
                 LINK panonav_scenegen_assets)
target_include_directories(scenegen_assets_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
