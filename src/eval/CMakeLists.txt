# SPDX-License-Identifier: Apache-2.0
# Accuracy metrics and the scenegen folder reader behind `panonav eval`. Only the image reader
# needs libpng; without PANONAV_WITH_IMAGE_IO it answers Unsupported.
if(PANONAV_WITH_IMAGE_IO)
  find_package(PNG REQUIRED)
  set(panonav_eval_images scene_images.cpp)
else()
  set(panonav_eval_images scene_images_disabled.cpp)
endif()

panonav_add_component(eval depth_errors.cpp confusion_matrix.cpp sector_errors.cpp metrics.cpp
                      scene_meta.cpp scene_folder.cpp ${panonav_eval_images})
if(PANONAV_WITH_IMAGE_IO)
  target_link_libraries(panonav_eval PUBLIC PNG::PNG)
endif()
