# SPDX-License-Identifier: Apache-2.0
# The photoreal renderer (tools/scenegen/render, docs/RENDERING.md): exact depth and labels
# against hand-worked distances and the analytic ray caster, radiance against the point-light
# formula, thread-count independence, the camera effects and the film. Small images: the whole
# binary runs in a few seconds.
panonav_add_test(scenegen_render_test
  render_test_scenes.cpp
  render_truth_test.cpp
  render_radiance_test.cpp
  render_options_test.cpp
  embree_scene_test.cpp
  material_lookup_test.cpp
  indirect_filter_test.cpp
  camera_effects_test.cpp
  film_test.cpp
  LINK panonav_photoreal_bench_room)
