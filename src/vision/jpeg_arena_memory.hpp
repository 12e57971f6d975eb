// SPDX-License-Identifier: Apache-2.0
// A libjpeg memory manager (struct jpeg_memory_mgr) that serves every request from one buffer
// allocated at start-up, so decoding a frame makes no heap allocation. The stock manager
// mallocs its pools for each image and frees them when the image ends; this one bumps a pointer
// through a permanent region (tables that live as long as the decoder: quantisation and
// Huffman tables, the source manager) and an image region that free_pool(JPOOL_IMAGE) rewinds.
// Virtual arrays (the whole-image coefficient buffers of progressive JPEG) live in the image
// region too, never on backing store. A request that does not fit ends the decode with
// JERR_OUT_OF_MEMORY through the error manager, like the stock manager.
#pragma once

#include <cstddef>
#include <cstdio>

#include <jpeglib.h>

namespace panonav::vision::detail {

struct JpegArenaMemory {
  jpeg_memory_mgr pub;  // first, so that cinfo->mem can be cast back to the whole manager
  unsigned char* base;
  std::size_t permanent_bytes;  // region [0, permanent_bytes)
  std::size_t total_bytes;      // image region [permanent_bytes, total_bytes)
  std::size_t permanent_used;
  std::size_t image_used;                // offset from the start of the image region
  std::size_t image_peak;                // most image bytes one frame has used, for sizing reports
  struct jvirt_sarray_control* sarrays;  // requested in this image, not yet realised
  struct jvirt_barray_control* barrays;
  bool out_of_memory;  // the last failure was a request that did not fit
};

// Sets up `m` over `memory` (64-byte aligned, `bytes` long, the first `permanent_bytes` for the
// permanent pool). Install with cinfo->mem = &m->pub after jpeg_create_decompress, and put the
// stock manager back before jpeg_destroy_decompress (it frees what it allocated itself).
void init_jpeg_arena_memory(JpegArenaMemory* m, unsigned char* memory, std::size_t bytes,
                            std::size_t permanent_bytes);

}  // namespace panonav::vision::detail
