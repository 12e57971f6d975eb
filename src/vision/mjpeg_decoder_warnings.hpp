// SPDX-License-Identifier: Apache-2.0
// Which libjpeg warnings end a decode, for the camera decoder (mjpeg_decoder.cpp) and the file
// decoder (platform/codecs/jpeg_codec.cpp) alike. libjpeg reports damaged data only as a
// warning and then makes something up (grey for data it could not decode, zeros for a bad code,
// the standard tables for a lost one, a guessed colour space), so a decoder whose pixels steer a
// robot treats every warning as fatal except those after which, by what libjpeg does next, no
// pixel can differ from the undamaged file's. A code a later libjpeg adds is fatal too.
//
// JPEG has no checksum: damage that the entropy decoder resynchronises after (Huffman codes
// often do) raises no warning at all and cannot be caught here.
#pragma once

#include <cstdio>  // jpeglib.h needs FILE and size_t declared before it

#include <jerror.h>
#include <jpeglib.h>

namespace panonav::vision::detail {

// Harmless (libjpeg decodes the same pixels):
//   JWRN_JFIF_MAJOR      an unknown JFIF version in APP0; what libjpeg reads from APP0 (density,
//                        thumbnail size) never reaches the pixels.
//   JWRN_NOT_SEQUENTIAL  a sequential scan whose Ss/Se/Ah/Al are not 0/63/0/0 (some encoders
//                        write zeros); libjpeg ignores those fields for sequential JPEG.
//   JWRN_BOGUS_ICC       a malformed ICC profile marker; only jpeg_read_icc_profile reads it,
//                        and panonav never calls it.
// Fatal, with what libjpeg would have done:
//   JWRN_JPEG_EOF, JWRN_HIT_MARKER        data ran out: the rest of the image is grey.
//   JWRN_HUFF_BAD_CODE, JWRN_ARITH_BAD_CODE  an undecodable code: zeros from there on.
//   JWRN_EXTRANEOUS_DATA  bytes no segment accounts for before a marker (the standard allows
//                        only FF fill bytes there). After a scan, the entropy decoder finished
//                        before its data did: it was desynchronised. Before the first scan, a
//                        segment whose marker was lost (a Huffman table, which libjpeg then
//                        replaces with the standard ones).
//   JWRN_MUST_RESYNC      a restart marker missing or out of order: MCUs skipped or grey.
//   JWRN_BOGUS_PROGRESSION  a progressive scan out of sequence: coefficients missing or wrong.
//   JWRN_ADOBE_XFORM      an unknown Adobe colour transform: libjpeg guesses the colour space.
//   JWRN_TOO_MUCH_DATA    more scanlines read than the image has (a caller's bug).
inline bool jpeg_warning_is_harmless(int msg_code) {
  switch (msg_code) {
    case JWRN_JFIF_MAJOR:
    case JWRN_NOT_SEQUENTIAL:
    case JWRN_BOGUS_ICC:
      return true;
    default:
      return false;
  }
}

}  // namespace panonav::vision::detail
