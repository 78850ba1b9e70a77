/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_vn_encode.h
 * @brief Test support (host only): the VectorNav common-group encoder, the counterpart of
 *        imcbf_vn_push for tests, fuzzing and the simulated sensor of the firmware replay.
 */
#ifndef IMCBF_VN_ENCODE_H
#define IMCBF_VN_ENCODE_H

#include "imcbf/imcbf_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Encode a common-group packet with the fields in packet->present (the decoder's
 *        counterpart, for tests and simulated sensors).
 * @param[in] packet values; present must only name fields this codec decodes or skips.
 * @param[out] out caller-owned, at least IMCBF_VN_MAX_PACKET bytes.
 * @param[in] out_len length of out.
 * @param[out] written bytes written.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (bit 15 set, or a
 *         float field that is not finite or outside the float range, +-3.4e38; nothing is
 *         written then) or IMCBF_ERR_BUFFER_TOO_SMALL.
 */
imcbf_error_t imcbf_vn_encode_common(const imcbf_vn_common_t *packet, uint8_t *out, uint32_t out_len,
                                     uint32_t *written);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_VN_ENCODE_H */
