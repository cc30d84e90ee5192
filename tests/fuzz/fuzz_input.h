/*
 * fuzz_input.h - reading typed values from a fuzzer's byte string (shared by
 * the libFuzzer targets in tests/fuzz/).  Every reader returns a defined
 * value once the bytes run out, so a target never reads past its input.
 */
#ifndef SPH_FUZZ_INPUT_H
#define SPH_FUZZ_INPUT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct fuzz_input {
    const uint8_t *data;
    size_t size, pos;
} fuzz_input;

static inline int fi_left(const fuzz_input *in) { return in->pos < in->size; }

static inline unsigned fi_u8(fuzz_input *in)
{
    return in->pos < in->size ? in->data[in->pos++] : 0u;
}

static inline unsigned fi_u16(fuzz_input *in)
{
    unsigned lo = fi_u8(in);
    return lo | (fi_u8(in) << 8);
}

/* Any double bit pattern: NaN, inf, denormals, huge values. */
static inline double fi_raw_double(fuzz_input *in)
{
    uint8_t b[8] = {0};
    for (int k = 0; k < 8; k++)
        b[k] = (uint8_t)fi_u8(in);
    double v;
    memcpy(&v, b, sizeof v);
    return v;
}

/* A double that is usually ordinary: the first byte picks a raw bit pattern,
 * a special value, or a small multiple of 1/16. */
static inline double fi_double(fuzz_input *in)
{
    unsigned sel = fi_u8(in);
    switch (sel & 7u) {
    case 0: return fi_raw_double(in);
    case 1: {
        static const double special[] = {0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300,
                                         -1e300, 4.9e-324, 1.7976931348623157e308,
                                         0.5, 2.0, 1e15, 1e-12};
        return special[fi_u8(in) % (sizeof special / sizeof special[0])];
    }
    case 2: {
        unsigned k = fi_u8(in);
        return k & 1u ? (k & 2u ? HUGE_VAL : -HUGE_VAL) : NAN;
    }
    default:
        return (double)(int16_t)fi_u16(in) / 16.0;
    }
}

/* A NUL-terminated string of up to cap - 1 bytes (any byte but NUL). */
static inline const char *fi_string(fuzz_input *in, char *buf, size_t cap)
{
    size_t len = fi_u8(in) % cap;
    size_t k = 0;
    while (k < len && fi_left(in)) {
        unsigned c = fi_u8(in);
        buf[k++] = (char)(c ? c : 'x');
    }
    buf[k] = '\0';
    return buf;
}

#endif
