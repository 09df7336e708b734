/*
 * mr_test.h - the tiny test harness. A test program is a list of named
 * cases; a case passes when none of its checks failed. The program ends
 * with the line "<program>: N passed, N failed" and exits non-zero on a
 * failure.
 *
 *   static void t_mul(void) { MR_CHECK(mr_mul_q16(a, b) == c); }
 *   int main(void) { MR_RUN(t_mul); return mr_test_end("test_fixed"); }
 *
 * Table-driven cases call mr_test_case(name, ok) once per row.
 */
#ifndef MR_TEST_H
#define MR_TEST_H
#include <stdint.h>
#include <stdio.h>

static int mr_test_passed, mr_test_failed, mr_test_case_bad;
static const char *mr_test_name = "";

#define MR_CHECK(c)                                                          \
    do {                                                                     \
        if (!(c)) {                                                          \
            mr_test_case_bad = 1;                                            \
            fprintf(stderr, "%s:%d: %s: check failed: %s\n", __FILE__,       \
                    __LINE__, mr_test_name, #c);                             \
        }                                                                    \
    } while (0)
#define MR_CHECKF(c, ...)                                                    \
    do {                                                                     \
        if (!(c)) {                                                          \
            mr_test_case_bad = 1;                                            \
            fprintf(stderr, "%s:%d: %s: check failed: %s: ", __FILE__,       \
                    __LINE__, mr_test_name, #c);                             \
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
        }                                                                    \
    } while (0)

static void mr_test_run(const char *name, void (*fn)(void))
{
    mr_test_name = name;
    mr_test_case_bad = 0;
    fn();
    if (mr_test_case_bad) {
        mr_test_failed++;
        fprintf(stderr, "FAIL %s\n", name);
    } else {
        mr_test_passed++;
    }
}
#define MR_RUN(fn) mr_test_run(#fn, fn)

/* Seeded generators shared by the randomized cases (each test keeps its
 * own state, so its sequence does not depend on the other tests):
 * xorshift64* and a 64-bit LCG giving the high 31 bits. */
static inline uint64_t mr_test_xorshift64s(uint64_t *state)
{
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    return *state * 2685821657736338717ull;
}
static inline uint32_t mr_test_lcg31(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(*state >> 33);
}

static void mr_test_case(const char *name, int ok)
{
    if (ok)
        mr_test_passed++;
    else {
        mr_test_failed++;
        fprintf(stderr, "FAIL %s: %s\n", mr_test_name, name);
    }
}

static int mr_test_end(const char *program)
{
    printf("%s: %d passed, %d failed\n", program, mr_test_passed, mr_test_failed);
    return mr_test_failed != 0;
}
#endif
