// SPDX-License-Identifier: Apache-2.0
#include "vision/jpeg_arena_memory.hpp"

#include <cstring>
#include <type_traits>

#include <jerror.h>

// The virtual array control blocks are opaque in jpeglib.h; each memory manager defines its own.
// Both kinds have the same fields (rows of samples or of DCT blocks), so one template serves.
template <typename Row>
struct VirtualArrayControl {
  Row* rows;  // all rows, realised at once
  JDIMENSION per_row;
  JDIMENSION num_rows;
  boolean pre_zero;
  VirtualArrayControl* next;
};
struct jvirt_sarray_control : VirtualArrayControl<JSAMPROW> {};
struct jvirt_barray_control : VirtualArrayControl<JBLOCKROW> {};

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

// One block: the row pointers, then the rows, each row rounded to the alignment. Row is
// JSAMPROW (samples) or JBLOCKROW (DCT coefficient blocks).
template <typename Row>
Row* alloc_rows(j_common_ptr cinfo, int pool_id, JDIMENSION per_row, JDIMENSION num_rows) {
  using Element = std::remove_pointer_t<Row>;
  const std::size_t row_bytes = round_up(static_cast<std::size_t>(per_row) * sizeof(Element));
  const std::size_t pointers = round_up(sizeof(Row) * num_rows);
  auto* block = static_cast<unsigned char*>(take(cinfo, pool_id, pointers + row_bytes * num_rows));
  auto* rows = reinterpret_cast<Row*>(block);
  for (JDIMENSION r = 0; r < num_rows; ++r) {
    rows[r] = reinterpret_cast<Row>(block + pointers + row_bytes * r);
  }
  return rows;
}

JSAMPARRAY alloc_sarray(j_common_ptr cinfo, int pool_id, JDIMENSION samples_per_row,
                        JDIMENSION num_rows) {
  return alloc_rows<JSAMPROW>(cinfo, pool_id, samples_per_row, num_rows);
}

JBLOCKARRAY alloc_barray(j_common_ptr cinfo, int pool_id, JDIMENSION blocks_per_row,
                         JDIMENSION num_rows) {
  return alloc_rows<JBLOCKROW>(cinfo, pool_id, blocks_per_row, num_rows);
}

// Virtual arrays are whole in memory, so max_access (the stock manager's strip height) is moot.
template <typename Control>
Control* request_virtual(j_common_ptr cinfo, int pool_id, boolean pre_zero, JDIMENSION per_row,
                         JDIMENSION num_rows, Control*& list) {
  if (pool_id != JPOOL_IMAGE) ERREXIT1(cinfo, JERR_BAD_POOL_ID, pool_id);
  auto* v = static_cast<Control*>(take(cinfo, pool_id, sizeof(Control)));
  v->rows = nullptr;
  v->per_row = per_row;
  v->num_rows = num_rows;
  v->pre_zero = pre_zero;
  v->next = list;
  list = v;
  return v;
}

jvirt_sarray_ptr request_virt_sarray(j_common_ptr cinfo, int pool_id, boolean pre_zero,
                                     JDIMENSION samples_per_row, JDIMENSION num_rows,
                                     JDIMENSION /*max_access*/) {
  return request_virtual(cinfo, pool_id, pre_zero, samples_per_row, num_rows,
                         arena_of(cinfo)->sarrays);
}

jvirt_barray_ptr request_virt_barray(j_common_ptr cinfo, int pool_id, boolean pre_zero,
                                     JDIMENSION blocks_per_row, JDIMENSION num_rows,
                                     JDIMENSION /*max_access*/) {
  return request_virtual(cinfo, pool_id, pre_zero, blocks_per_row, num_rows,
                         arena_of(cinfo)->barrays);
}

template <typename Control>
void realize(j_common_ptr cinfo, Control* list) {
  using Element = std::remove_pointer_t<std::remove_pointer_t<decltype(list->rows)>>;
  for (Control* v = list; v != nullptr; v = static_cast<Control*>(v->next)) {
    if (v->rows != nullptr) continue;
    v->rows = alloc_rows<std::remove_pointer_t<decltype(v->rows)>>(cinfo, JPOOL_IMAGE, v->per_row,
                                                                   v->num_rows);
    if (v->pre_zero) {
      for (JDIMENSION r = 0; r < v->num_rows; ++r) {
        std::memset(v->rows[r], 0, static_cast<std::size_t>(v->per_row) * sizeof(Element));
      }
    }
  }
}

void realize_virt_arrays(j_common_ptr cinfo) {
  JpegArenaMemory* m = arena_of(cinfo);
  realize(cinfo, m->sarrays);
  realize(cinfo, m->barrays);
}

template <typename Control>
auto access_virtual(j_common_ptr cinfo, Control* v, JDIMENSION start_row, JDIMENSION num_rows) {
  if (v->rows == nullptr) ERREXIT(cinfo, JERR_VIRTUAL_BUG);
  if (start_row > v->num_rows || num_rows > v->num_rows - start_row) {
    ERREXIT(cinfo, JERR_BAD_VIRTUAL_ACCESS);
  }
  return v->rows + start_row;
}

JSAMPARRAY access_virt_sarray(j_common_ptr cinfo, jvirt_sarray_ptr v, JDIMENSION start_row,
                              JDIMENSION num_rows, boolean /*writable*/) {
  return access_virtual(cinfo, v, start_row, num_rows);
}

JBLOCKARRAY access_virt_barray(j_common_ptr cinfo, jvirt_barray_ptr v, JDIMENSION start_row,
                               JDIMENSION num_rows, boolean /*writable*/) {
  return access_virtual(cinfo, v, start_row, num_rows);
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
