/*
 * tt_check.h - the parts the on-target checks share (persp_t1.c,
 * setup_t1.c, clip_t1.c: a core routine against a C reference on the
 * Cortex-M0 under QEMU, one result line by semihosting): a xorshift32
 * generator (TT_RND_SEED, the same sequence on every run) and the
 * decimal output without printf.
 */
#ifndef TT_CHECK_H
#define TT_CHECK_H
#include <stdint.h>

#ifndef TT_RND_SEED
#define TT_RND_SEED 0x2545F491u
#endif
static uint32_t rs = TT_RND_SEED;
static inline uint32_t rnd(void)
{
    rs ^= rs << 13;
    rs ^= rs >> 17;
    rs ^= rs << 5;
    return rs;
}

/* v in decimal at p; returns the end */
static inline char *put_u(char *p, uint32_t v)
{
    char t[12];
    int n = 0;
    do {
        t[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (n)
        *p++ = t[--n];
    return p;
}

/* s at p (without its 0); returns the end */
static inline char *put_s(char *p, const char *s)
{
    while (*s)
        *p++ = *s++;
    return p;
}
#endif
