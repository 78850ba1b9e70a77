/**
 * @file imcbf_codec.h
 * @brief Internal: the pieces the SBUS, CRSF and VectorNav codecs share (lib/imcbf_codec.c).
 */
#ifndef IMCBF_CODEC_H
#define IMCBF_CODEC_H

#include "imcbf/imcbf_protocol.h"

/** Drop the first n bytes of buf[0..*len), a buffer of capacity bytes (bounded by capacity). */
void imcbf_codec_drop(uint8_t *buf, uint32_t *len, uint32_t n, uint32_t capacity);

/** The 16 11-bit channels, LSB first, from 22 bytes of data (SBUS and CRSF RC packing). */
void imcbf_rc_unpack(const uint8_t *data, uint16_t *channels);

/** 1 if every one of the 16 channels is <= IMCBF_RC_VALUE_MAX. */
uint32_t imcbf_rc_valid(const uint16_t *channels);

/** Pack 16 channels (each <= IMCBF_RC_VALUE_MAX) into 22 bytes, 11 bits each, LSB first. */
void imcbf_rc_pack(const uint16_t *channels, uint8_t *data);

#endif /* IMCBF_CODEC_H */
