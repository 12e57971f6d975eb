// SPDX-License-Identifier: Apache-2.0
#include "vision/jpeg_arena_memory.hpp"

#include <cstring>

#include <jerror.h>

// The virtual array control blocks are opaque in jpeglib.h; each memory manager defines its own.
struct jvirt_sarray_control {
  JSAMPARRAY rows;  // all rows, realised at once
  JDIMENSION samples_per_row;
  JDIMENSION num_rows;
  boolean pre_zero;
  jvirt_sarray_control* next;
};

struct jvirt_barray_control {
  JBLOCKARRAY rows;
  JDIMENSION blocks_per_row;
  JDIMENSION num_rows;
  boolean pre_zero;
  jvirt_barray_control* next;
};

namespace panonav::vision::detail {
namespace {

// Every block starts on a cache line; libjpeg-turbo's SIMD routines want 32-byte aligned rows
// and may store up to the next multiple of 32 bytes, which rounding row sizes to 64 covers.
constexpr std::size_t kAlign = 64;

constexpr std::size_t round_up(std::size_t n) {
  return (n + kAlign - 1) / kAlign * kAlign;
}

JpegArenaMemory* arena_of(j_common_ptr cinfo) {
  return reinterpret_cast<JpegArenaMemory*>(cinfo->mem);
}

void* take(j_common_ptr cinfo, int pool_id, std::size_t bytes) {
  JpegArenaMemory* m = arena_of(cinfo);
  const std::size_t need = round_up(bytes == 0 ? 1 : bytes);
  if (pool_id == JPOOL_PERMANENT) {
    if (need <= m->permanent_bytes - m->permanent_used) {
      void* p = m->base + m->permanent_used;
      m->permanent_used += need;
      return p;
    }
  } else if (pool_id == JPOOL_IMAGE) {
    const std::size_t region = m->total_bytes - m->permanent_bytes;
    if (need <= region - m->image_used) {
      void* p = m->base + m->permanent_bytes + m->image_used;
      m->image_used += need;
      if (m->image_used > m->image_peak) m->image_peak = m->image_used;
      return p;
    }
  } else {
    ERREXIT1(cinfo, JERR_BAD_POOL_ID, pool_id);
  }
  m->out_of_memory = true;
  ERREXIT1(cinfo, JERR_OUT_OF_MEMORY, pool_id);
  return nullptr;  // not reached: error_exit does not return
}

void* alloc_small(j_common_ptr cinfo, int pool_id, std::size_t bytes) {
  return take(cinfo, pool_id, bytes);
}

void* alloc_large(j_common_ptr cinfo, int pool_id, std::size_t bytes) {
  return take(cinfo, pool_id, bytes);
}

// One block: the row pointers, then the rows, each row rounded to the alignment.
JSAMPARRAY alloc_sarray(j_common_ptr cinfo, int pool_id, JDIMENSION samples_per_row,
                        JDIMENSION num_rows) {
  const std::size_t row_bytes =
      round_up(static_cast<std::size_t>(samples_per_row) * sizeof(JSAMPLE));
  const std::size_t pointers = round_up(sizeof(JSAMPROW) * num_rows);
  auto* block = static_cast<unsigned char*>(take(cinfo, pool_id, pointers + row_bytes * num_rows));
  auto* rows = reinterpret_cast<JSAMPARRAY>(block);
  for (JDIMENSION r = 0; r < num_rows; ++r) {
    rows[r] = reinterpret_cast<JSAMPROW>(block + pointers + row_bytes * r);
  }
  return rows;
}

JBLOCKARRAY alloc_barray(j_common_ptr cinfo, int pool_id, JDIMENSION blocks_per_row,
                         JDIMENSION num_rows) {
  const std::size_t row_bytes = round_up(static_cast<std::size_t>(blocks_per_row) * sizeof(JBLOCK));
  const std::size_t pointers = round_up(sizeof(JBLOCKROW) * num_rows);
  auto* block = static_cast<unsigned char*>(take(cinfo, pool_id, pointers + row_bytes * num_rows));
  auto* rows = reinterpret_cast<JBLOCKARRAY>(block);
  for (JDIMENSION r = 0; r < num_rows; ++r) {
    rows[r] = reinterpret_cast<JBLOCKROW>(block + pointers + row_bytes * r);
  }
  return rows;
}

// Virtual arrays are whole in memory, so max_access (the stock manager's strip height) is moot.
jvirt_sarray_ptr request_virt_sarray(j_common_ptr cinfo, int pool_id, boolean pre_zero,
                                     JDIMENSION samples_per_row, JDIMENSION num_rows,
                                     JDIMENSION /*max_access*/) {
  if (pool_id != JPOOL_IMAGE) ERREXIT1(cinfo, JERR_BAD_POOL_ID, pool_id);
  auto* v = static_cast<jvirt_sarray_control*>(take(cinfo, pool_id, sizeof(jvirt_sarray_control)));
  *v = {nullptr, samples_per_row, num_rows, pre_zero, arena_of(cinfo)->sarrays};
  arena_of(cinfo)->sarrays = v;
  return v;
}

jvirt_barray_ptr request_virt_barray(j_common_ptr cinfo, int pool_id, boolean pre_zero,
                                     JDIMENSION blocks_per_row, JDIMENSION num_rows,
                                     JDIMENSION /*max_access*/) {
  if (pool_id != JPOOL_IMAGE) ERREXIT1(cinfo, JERR_BAD_POOL_ID, pool_id);
  auto* v = static_cast<jvirt_barray_control*>(take(cinfo, pool_id, sizeof(jvirt_barray_control)));
  *v = {nullptr, blocks_per_row, num_rows, pre_zero, arena_of(cinfo)->barrays};
  arena_of(cinfo)->barrays = v;
  return v;
}

void realize_virt_arrays(j_common_ptr cinfo) {
  JpegArenaMemory* m = arena_of(cinfo);
  for (jvirt_sarray_control* v = m->sarrays; v != nullptr; v = v->next) {
    if (v->rows != nullptr) continue;
    v->rows = alloc_sarray(cinfo, JPOOL_IMAGE, v->samples_per_row, v->num_rows);
    if (v->pre_zero) {
      for (JDIMENSION r = 0; r < v->num_rows; ++r) {
        std::memset(v->rows[r], 0, static_cast<std::size_t>(v->samples_per_row) * sizeof(JSAMPLE));
      }
    }
  }
  for (jvirt_barray_control* v = m->barrays; v != nullptr; v = v->next) {
    if (v->rows != nullptr) continue;
    v->rows = alloc_barray(cinfo, JPOOL_IMAGE, v->blocks_per_row, v->num_rows);
    if (v->pre_zero) {
      for (JDIMENSION r = 0; r < v->num_rows; ++r) {
        std::memset(v->rows[r], 0, static_cast<std::size_t>(v->blocks_per_row) * sizeof(JBLOCK));
      }
    }
  }
}

JSAMPARRAY access_virt_sarray(j_common_ptr cinfo, jvirt_sarray_ptr v, JDIMENSION start_row,
                              JDIMENSION num_rows, boolean /*writable*/) {
  if (v->rows == nullptr) ERREXIT(cinfo, JERR_VIRTUAL_BUG);
  if (start_row > v->num_rows || num_rows > v->num_rows - start_row) {
    ERREXIT(cinfo, JERR_BAD_VIRTUAL_ACCESS);
  }
  return v->rows + start_row;
}

JBLOCKARRAY access_virt_barray(j_common_ptr cinfo, jvirt_barray_ptr v, JDIMENSION start_row,
                               JDIMENSION num_rows, boolean /*writable*/) {
  if (v->rows == nullptr) ERREXIT(cinfo, JERR_VIRTUAL_BUG);
  if (start_row > v->num_rows || num_rows > v->num_rows - start_row) {
    ERREXIT(cinfo, JERR_BAD_VIRTUAL_ACCESS);
  }
  return v->rows + start_row;
}

void free_pool(j_common_ptr cinfo, int pool_id) {
  JpegArenaMemory* m = arena_of(cinfo);
  if (pool_id == JPOOL_IMAGE) {
    m->image_used = 0;
    m->sarrays = nullptr;
    m->barrays = nullptr;
  } else if (pool_id == JPOOL_PERMANENT) {
    // Only reached through self_destruct, which the decoder routes to the stock manager; the
    // arena itself is freed by its owner.
    m->permanent_used = 0;
  }
}

void self_destruct(j_common_ptr cinfo) {
  free_pool(cinfo, JPOOL_IMAGE);
  free_pool(cinfo, JPOOL_PERMANENT);
  cinfo->mem = nullptr;
}

}  // namespace

void init_jpeg_arena_memory(JpegArenaMemory* m, unsigned char* memory, std::size_t bytes,
                            std::size_t permanent_bytes) {
  std::memset(m, 0, sizeof *m);
  m->pub.alloc_small = alloc_small;
  m->pub.alloc_large = alloc_large;
  m->pub.alloc_sarray = alloc_sarray;
  m->pub.alloc_barray = alloc_barray;
  m->pub.request_virt_sarray = request_virt_sarray;
  m->pub.request_virt_barray = request_virt_barray;
  m->pub.realize_virt_arrays = realize_virt_arrays;
  m->pub.access_virt_sarray = access_virt_sarray;
  m->pub.access_virt_barray = access_virt_barray;
  m->pub.free_pool = free_pool;
  m->pub.self_destruct = self_destruct;
  m->pub.max_memory_to_use = static_cast<long>(bytes);
  m->pub.max_alloc_chunk = static_cast<long>(bytes);
  m->base = memory;
  m->total_bytes = bytes;
  m->permanent_bytes = permanent_bytes < bytes ? permanent_bytes : bytes;
}

}  // namespace panonav::vision::detail
