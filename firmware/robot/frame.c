#include "robot/frame.h"

#include <string.h>

#include "common/crc16.h"

typedef enum {
    PREFIX_NEED_MORE = 0,
    PREFIX_COMPLETE,
    PREFIX_SKIP, /* buf[0] (or the pair) is not a sync pair */
    PREFIX_BAD_LENGTH,
    PREFIX_BAD_VERSION,
    PREFIX_BAD_TYPE,
    PREFIX_BAD_CRC
} prefix_t;

bool frame_parser_init(frame_parser_t *p, const frame_format_t *format)
{
    memset(p, 0, sizeof(*p));
    if (format->type_count == 0u || format->type_count > FRAME_MAX_TYPES) {
        return false;
    }
    for (unsigned i = 0; i < format->type_count; ++i) {
        if (format->lengths[i] < FRAME_MIN_BYTES || format->lengths[i] > FRAME_MAX_BYTES) {
            return false;
        }
    }
    p->format = *format;
    return true;
}

static bool length_known(const frame_format_t *f, uint8_t length)
{
    for (unsigned i = 0; i < f->type_count; ++i) {
        if (f->lengths[i] == length) {
            return true;
        }
    }
    return false;
}

static bool type_matches(const frame_format_t *f, uint8_t type, uint8_t length)
{
    for (unsigned i = 0; i < f->type_count; ++i) {
        if (f->types[i] == type && f->lengths[i] == length) {
            return true;
        }
    }
    return false;
}

static uint16_t crc_of(const uint8_t *frame, uint8_t length)
{
    return crc16_ccitt(frame, (size_t)length - FRAME_CRC_BYTES);
}

/* Judges the first n bytes of a candidate. */
static prefix_t judge(const frame_format_t *f, const uint8_t *b, uint8_t n)
{
    if (n > FRAME_OFS_SYNC0 && b[FRAME_OFS_SYNC0] != f->sync0) {
        return PREFIX_SKIP;
    }
    if (n > FRAME_OFS_SYNC1 && b[FRAME_OFS_SYNC1] != f->sync1) {
        return PREFIX_SKIP;
    }
    if (n > FRAME_OFS_LENGTH && !length_known(f, b[FRAME_OFS_LENGTH])) {
        return PREFIX_BAD_LENGTH;
    }
    if (n > FRAME_OFS_VERSION && b[FRAME_OFS_VERSION] != f->version) {
        return PREFIX_BAD_VERSION;
    }
    if (n > FRAME_OFS_TYPE && !type_matches(f, b[FRAME_OFS_TYPE], b[FRAME_OFS_LENGTH])) {
        return PREFIX_BAD_TYPE;
    }
    if (n <= FRAME_OFS_TYPE || n < b[FRAME_OFS_LENGTH]) {
        return PREFIX_NEED_MORE;
    }
    const uint8_t length = b[FRAME_OFS_LENGTH];
    if (frame_get_u16(&b[length - FRAME_CRC_BYTES]) != crc_of(b, length)) {
        return PREFIX_BAD_CRC;
    }
    return PREFIX_COMPLETE;
}

/* Judges a candidate whose first n-1 bytes were already judged "need more": only the
 * newest byte can change the verdict (the fast path of every byte fed). */
static prefix_t judge_newest(const frame_format_t *f, const uint8_t *b, uint8_t n)
{
    switch (n - 1u) {
    case FRAME_OFS_SYNC0:
        return b[0] == f->sync0 ? PREFIX_NEED_MORE : PREFIX_SKIP;
    case FRAME_OFS_SYNC1:
        return b[1] == f->sync1 ? PREFIX_NEED_MORE : PREFIX_SKIP;
    case FRAME_OFS_LENGTH:
        return length_known(f, b[FRAME_OFS_LENGTH]) ? PREFIX_NEED_MORE : PREFIX_BAD_LENGTH;
    case FRAME_OFS_VERSION:
        return b[FRAME_OFS_VERSION] == f->version ? PREFIX_NEED_MORE : PREFIX_BAD_VERSION;
    case FRAME_OFS_TYPE:
        return type_matches(f, b[FRAME_OFS_TYPE], b[FRAME_OFS_LENGTH]) ? PREFIX_NEED_MORE : PREFIX_BAD_TYPE;
    default: {
        const uint8_t length = b[FRAME_OFS_LENGTH];
        if (n < length) {
            return PREFIX_NEED_MORE;
        }
        return frame_get_u16(&b[length - FRAME_CRC_BYTES]) == crc_of(b, length) ? PREFIX_COMPLETE
                                                                                : PREFIX_BAD_CRC;
    }
    }
}

/* Drops the first byte of the candidate and everything up to the next sync0. */
static void drop_candidate(frame_parser_t *p, bool count_as_skipped)
{
    uint8_t j = 1u;
    while (j < p->len && p->buf[j] != p->format.sync0) {
        ++j;
    }
    if (count_as_skipped) {
        p->counters.skipped_bytes += j;
    }
    p->len = (uint8_t)(p->len - j);
    memmove(p->buf, &p->buf[j], p->len);
}

/* Every byte but a frame's body bytes (frame_parser_feed): the header's, the last, the
 * rejections with their rescans. Out of line, so the body bytes' path saves no registers. */
__attribute__((noinline)) static bool feed_judged(frame_parser_t *p, uint8_t byte)
{
    if (p->len >= FRAME_MAX_BYTES) { /* cannot happen with a checked format; stay safe */
        p->len = 0u;
    }
    p->buf[p->len++] = byte;
    bool rescan = false;
    /* Each pass either needs more bytes, completes, or drops at least one byte: bounded. */
    for (;;) {
        const prefix_t r =
            rescan ? judge(&p->format, p->buf, p->len) : judge_newest(&p->format, p->buf, p->len);
        rescan = true;
        switch (r) {
        case PREFIX_NEED_MORE:
            return false;
        case PREFIX_COMPLETE:
            p->frame_len = p->len;
            p->len = 0u;
            ++p->counters.frames;
            return true;
        case PREFIX_SKIP:
            drop_candidate(p, true);
            break;
        case PREFIX_BAD_LENGTH:
            ++p->counters.bad_length;
            drop_candidate(p, false);
            break;
        case PREFIX_BAD_VERSION:
            ++p->counters.bad_version;
            drop_candidate(p, false);
            break;
        case PREFIX_BAD_TYPE:
            ++p->counters.bad_type;
            drop_candidate(p, false);
            break;
        case PREFIX_BAD_CRC:
            ++p->counters.bad_crc;
            drop_candidate(p, false);
            break;
        default:
            p->len = 0u;
            return false;
        }
        if (p->len == 0u) {
            return false;
        }
    }
}

bool frame_parser_feed(frame_parser_t *p, uint8_t byte)
{
    /* The bytes held were judged "need more" (every call ends so, or empty). With the
     * header held and checked (a known length, at most FRAME_MAX_BYTES), a byte before
     * the frame's last is only stored: what judge_newest finds for it. */
    const uint8_t n = p->len;
    if (n > FRAME_OFS_TYPE && n + 1u < p->buf[FRAME_OFS_LENGTH] && n < FRAME_MAX_BYTES) {
        p->buf[n] = byte;
        p->len = (uint8_t)(n + 1u);
        return false;
    }
    return feed_judged(p, byte);
}

void frame_seal(const frame_format_t *format, uint8_t type, uint8_t *frame, uint8_t length)
{
    frame[FRAME_OFS_SYNC0] = format->sync0;
    frame[FRAME_OFS_SYNC1] = format->sync1;
    frame[FRAME_OFS_LENGTH] = length;
    frame[FRAME_OFS_VERSION] = format->version;
    frame[FRAME_OFS_TYPE] = type;
    frame_put_u16(&frame[length - FRAME_CRC_BYTES], crc_of(frame, length));
}

bool frame_check(const frame_format_t *format, const uint8_t *frame, size_t len)
{
    if (len < FRAME_MIN_BYTES || len > FRAME_MAX_BYTES || frame[FRAME_OFS_LENGTH] != len) {
        return false;
    }
    return judge(format, frame, (uint8_t)len) == PREFIX_COMPLETE;
}
