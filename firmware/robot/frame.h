/*
 * Byte-stream framing shared by the radio protocol (robot/radio.h) and the kicker link
 * (kicker/link.h): a byte-fed frame assembler with an explicit state struct.
 *
 * Every frame on both links has the same envelope (docs/radio_protocol.md, docs/kicker.md):
 *
 *   offset  size  field
 *   0       1     sync0                  (per link)
 *   1       1     sync1                  (per link)
 *   2       1     length: total frame bytes, sync and CRC included
 *   3       1     protocol version
 *   4       1     frame type             (per link; fixes the length)
 *   5..L-3        body
 *   L-2     2     CRC-16/CCITT-FALSE over bytes 0..L-3, little-endian
 *
 * The assembler promises:
 *   - a frame is reported only when sync, length, version, type (and its length) and the
 *     CRC all check; the caller then validates the body (address, field ranges);
 *   - a candidate is rejected as soon as a header byte is wrong, not only at its end;
 *   - after any rejection it rescans the bytes it already holds for the next sync pair,
 *     so a valid frame that starts inside garbage or inside a broken frame is still found
 *     (resynchronisation at every offset), with no byte fed twice by the caller;
 *   - each reason is counted (frame_counters_t); nothing is allocated; no callbacks.
 */
#ifndef SKUBA_FW_FRAME_H
#define SKUBA_FW_FRAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FRAME_MAX_BYTES 32u   /* longest frame any link may define (one radio payload) */
#define FRAME_HEADER_BYTES 5u /* sync0, sync1, length, version, type */
#define FRAME_CRC_BYTES 2u
#define FRAME_MIN_BYTES (FRAME_HEADER_BYTES + FRAME_CRC_BYTES)
#define FRAME_MAX_TYPES 2u

#define FRAME_OFS_SYNC0 0u
#define FRAME_OFS_SYNC1 1u
#define FRAME_OFS_LENGTH 2u
#define FRAME_OFS_VERSION 3u
#define FRAME_OFS_TYPE 4u
#define FRAME_OFS_BODY 5u

/* What one link's frames look like. `types[i]` has exactly `lengths[i]` bytes;
 * unused entries have length 0. */
typedef struct {
    uint8_t sync0;
    uint8_t sync1;
    uint8_t version;
    uint8_t type_count;
    uint8_t types[FRAME_MAX_TYPES];
    uint8_t lengths[FRAME_MAX_TYPES];
} frame_format_t;

/* Wrapping event counters (each reason once per rejected candidate). */
typedef struct {
    uint32_t frames;        /* frames whose envelope and CRC checked */
    uint32_t skipped_bytes; /* bytes discarded while hunting for the sync pair */
    uint32_t bad_length;    /* length byte not one of the format's lengths */
    uint32_t bad_version;   /* version byte differs */
    uint32_t bad_type;      /* unknown type, or a type that does not match the length */
    uint32_t bad_crc;       /* complete candidate whose CRC failed */
} frame_counters_t;

typedef struct {
    frame_format_t format;
    frame_counters_t counters;
    uint8_t buf[FRAME_MAX_BYTES]; /* candidate frame; after a true result, the frame */
    uint8_t len;                  /* bytes held in buf */
    uint8_t frame_len;            /* length of the frame reported by the last true result */
} frame_parser_t;

/* Returns false (and leaves `p` unusable) when the format is inconsistent: lengths
 * outside FRAME_MIN_BYTES..FRAME_MAX_BYTES or more than FRAME_MAX_TYPES types. */
bool frame_parser_init(frame_parser_t *p, const frame_format_t *format);

/* Feeds one received byte. Returns true when it completed a frame: the frame's bytes are
 * then p->buf[0 .. p->frame_len-1] until the next call. */
bool frame_parser_feed(frame_parser_t *p, uint8_t byte);

/* Writes sync, length, version and type into `frame` (which has `length` bytes) and
 * appends the CRC over the body the caller already wrote at FRAME_OFS_BODY. */
void frame_seal(const frame_format_t *format, uint8_t type, uint8_t *frame, uint8_t length);

/* Checks a whole frame held in memory (e.g. an LCM payload): true when sync, length,
 * version, type and CRC are right and `len` is the type's length. */
bool frame_check(const frame_format_t *format, const uint8_t *frame, size_t len);

/* Little-endian field access. */
static inline void frame_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}
static inline uint16_t frame_get_u16(const uint8_t *p) { return (uint16_t)(p[0] | ((uint16_t)p[1] << 8)); }
static inline void frame_put_i16(uint8_t *p, int16_t v) { frame_put_u16(p, (uint16_t)v); }
static inline int16_t frame_get_i16(const uint8_t *p)
{
    const uint16_t u = frame_get_u16(p);
    return u >= 0x8000u ? (int16_t)((int32_t)u - 65536) : (int16_t)u; /* no impl.-defined cast */
}

#ifdef __cplusplus
}
#endif

#endif
