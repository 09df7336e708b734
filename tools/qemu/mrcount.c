/*
 * mrcount.c - a QEMU 7.2 TCG plugin that counts executed guest
 * instructions, exactly, between two marker functions.
 *
 *   qemu-system-arm ... -plugin ./libmrcount.so,start=0xADDR,stop=0xADDR[,out=FILE]
 *
 * Every instruction gets one inline 64-bit add into a global counter (no
 * helper call). The instructions at `start` and `stop` (the entry points of
 * the guest's noinline bench_begin() / bench_end(); bit 0 of a Thumb
 * address is ignored) also get a callback: start remembers the counter,
 * stop prints one line per window,
 *
 *   mrcount: window N insns C
 *
 * and at exit "mrcount: total C". Output goes to FILE when out= is given,
 * else to stderr. Without start/stop only the total is printed.
 *
 * Profile: prof=N (N = window number, from 0) also gives every guest
 * instruction address its own inline counter (one table entry per address,
 * shared by retranslations) and, at the end of window N, prints
 *
 *   mrcount: pc 0xADDR insns C
 *
 * for each address executed in that window (C: its executions; the sum is
 * the window's count). tests/targets/mrprof.sh sums them per function.
 *
 * Debian ships no qemu-plugin.h, so the few API declarations used are
 * written out below (QEMU plugin API version 1, as spoken by QEMU 7.2).
 * Build: cc -O2 -shared -fPIC -fvisibility=hidden -o libmrcount.so mrcount.c
 * Single vCPU guests only (all the machines it is used with).
 */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the subset of qemu-plugin.h (API v1) this plugin uses ---- */
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* only passed through */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS = 0 };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
typedef void (*qemu_plugin_simple_cb_t)(qemu_plugin_id_t id);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index,
                                            void *userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id,
                                               struct qemu_plugin_tb *tb);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id,
                                           qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb,
                                                 size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op,
                                                void *ptr, uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags,
                                            void *userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id,
                                    qemu_plugin_udata_cb_t cb, void *userdata);

#define MR_EXPORT __attribute__((visibility("default")))
MR_EXPORT int qemu_plugin_version = 1;
MR_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                  int argc, char **argv);
/* ---- end of the API subset ---- */

static uint64_t count;       /* instructions executed so far */
static uint64_t begin_count; /* count at the last window start */
static int in_window;
static unsigned windows;
static uint64_t start_addr = UINT64_MAX, stop_addr = UINT64_MAX;
static FILE *out;

/* prof=N: per-address counters, an open-addressing table of fixed size
 * (entries never move: their counters are the targets of inline adds) */
typedef struct pc_ent {
    uint64_t va;    /* guest address; UINT64_MAX: free */
    uint64_t count; /* executions so far */
    uint64_t snap;  /* count at the start of the profiled window */
} pc_ent;
#define PC_BITS 18 /* 2^18 entries: > 256 KiB of Thumb code, 2 bytes each */
#define PC_SIZE ((size_t)1 << PC_BITS)
static pc_ent *pcs;
static long prof_window = -1;
static int pcs_full;

static pc_ent *pc_lookup(uint64_t va)
{
    size_t i = (size_t)((va >> 1) * 0x9E3779B97F4A7C15u >> (64 - PC_BITS));
    for (size_t k = 0; k < PC_SIZE; k++, i = (i + 1) & (PC_SIZE - 1)) {
        if (pcs[i].va == va)
            return &pcs[i];
        if (pcs[i].va == UINT64_MAX) {
            pcs[i].va = va;
            return &pcs[i];
        }
    }
    return NULL;
}

static int prof_this_window(void)
{
    return pcs && (long)windows == prof_window;
}

static void on_start(unsigned int vcpu, void *u)
{
    (void)vcpu;
    (void)u;
    begin_count = count;
    in_window = 1;
    if (prof_this_window())
        for (size_t i = 0; i < PC_SIZE; i++)
            pcs[i].snap = pcs[i].count;
}

static void on_stop(unsigned int vcpu, void *u)
{
    (void)vcpu;
    (void)u;
    if (!in_window)
        return;
    in_window = 0;
    fprintf(out, "mrcount: window %u insns %" PRIu64 "\n", windows,
            count - begin_count);
    if (prof_this_window()) {
        for (size_t i = 0; i < PC_SIZE; i++)
            if (pcs[i].va != UINT64_MAX && pcs[i].count != pcs[i].snap)
                fprintf(out, "mrcount: pc 0x%" PRIx64 " insns %" PRIu64 "\n", pcs[i].va,
                        pcs[i].count - pcs[i].snap);
        if (pcs_full)
            fprintf(out, "mrcount: profile table full: counts incomplete\n");
    }
    windows++;
    fflush(out);
}

static void on_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t n = qemu_plugin_tb_n_insns(tb);
    (void)id;
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t va = qemu_plugin_insn_vaddr(insn);
        /* The marker callbacks run before the marker's own count is added:
         * a window counts from bench_begin's first instruction up to, not
         * including, bench_end's first instruction. */
        if (va == start_addr)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_start,
                                                   QEMU_PLUGIN_CB_NO_REGS, NULL);
        if (va == stop_addr)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_stop,
                                                   QEMU_PLUGIN_CB_NO_REGS, NULL);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                   &count, 1);
        if (pcs) {
            pc_ent *e = pc_lookup(va);
            if (e)
                qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                           &e->count, 1);
            else
                pcs_full = 1;
        }
    }
}

static void at_exit(qemu_plugin_id_t id, void *u)
{
    (void)id;
    (void)u;
    fprintf(out, "mrcount: total %" PRIu64 "\n", count);
    fflush(out);
    if (out != stderr)
        fclose(out);
}

static int parse_addr(const char *s, uint64_t *v)
{
    char *end;
    unsigned long long x = strtoull(s, &end, 0);
    if (*s == '\0' || *end != '\0')
        return -1;
    *v = (uint64_t)x & ~(uint64_t)1; /* Thumb bit */
    return 0;
}

MR_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                  int argc, char **argv)
{
    (void)info;
    out = stderr;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "start=", 6) == 0) {
            if (parse_addr(a + 6, &start_addr))
                goto bad;
        } else if (strncmp(a, "stop=", 5) == 0) {
            if (parse_addr(a + 5, &stop_addr))
                goto bad;
        } else if (strncmp(a, "prof=", 5) == 0) {
            char *end;
            prof_window = strtol(a + 5, &end, 10);
            if (a[5] == '\0' || *end != '\0' || prof_window < 0)
                goto bad;
        } else if (strncmp(a, "out=", 4) == 0) {
            out = fopen(a + 4, "w");
            if (!out) {
                perror(a + 4);
                return -1;
            }
        } else {
            goto bad;
        }
        continue;
    bad:
        fprintf(stderr, "mrcount: bad argument '%s' (start=ADDR stop=ADDR prof=N out=FILE)\n", a);
        return -1;
    }
    if (prof_window >= 0) {
        pcs = malloc(PC_SIZE * sizeof *pcs);
        if (!pcs) {
            fprintf(stderr, "mrcount: out of memory\n");
            return -1;
        }
        for (size_t i = 0; i < PC_SIZE; i++)
            pcs[i] = (pc_ent){UINT64_MAX, 0, 0};
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
