/*
 * insn_count: a QEMU TCG plugin (plugin API version 1, as exported by QEMU 7.2)
 * that counts guest instructions executed between two marker addresses.
 *
 * Usage:
 *   qemu-system-arm ... -plugin ./libinsn_count.so,begin=0x1234,end=0x1240 \
 *                       -d plugin -D insn.log
 *
 * Counting: a segment opens when the instruction at `begin` is about to
 * execute and closes when the instruction at `end` is about to execute. The
 * count of a segment is every instruction executed in between, the marker
 * call's own body at `begin` included, the one at `end` excluded. Several
 * begin/end pairs give several segments. Bit 0 of the addresses (the Thumb
 * bit of an ELF function symbol) is ignored.
 *
 * Every instruction carries an inline "add 1" on a global counter (exact and
 * cheap); only the two marker instructions carry a callback, which snapshots
 * that counter. At exit the plugin prints, through qemu_plugin_outs (shown with
 * `-d plugin`):
 *   insn_count: segment=<i> count=<n>          one line per closed segment
 *   insn_count: segments=<k> total=<sum> begins=<b> ends=<e> all=<every insn>
 *   insn_count: max=<n> segment=<i>            the largest segment (all of them,
 *                                              also beyond the listed first 64)
 *   insn_count: tail_from=<N> max=<n> segment=<i>  with `tail_from=N`: the largest
 *                                              from segment N on
 *
 * Profiling (optional): with `profile=PATH` (and `profile_segment=N`, default
 * 1) every instruction below PROFILE_LIMIT also carries an inline "add 1" on
 * its own per-address counter; the counters are snapshotted when segment N
 * opens and closes, and at exit PATH gets one line `0x<addr> <count>` per
 * instruction executed in segment N (sum = that segment's count).
 *
 * The declarations below are the subset of QEMU's qemu-plugin.h (v1) this
 * plugin uses, written out so no QEMU headers or glib are needed to build it.
 * Single vCPU only (the Cortex-M machines have one).
 */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- qemu-plugin.h, API version 1 (subset) ---- */
#define QEMU_PLUGIN_EXPORT __attribute__((visibility("default")))
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* opaque here: not read */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags {
    QEMU_PLUGIN_CB_NO_REGS,
    QEMU_PLUGIN_CB_R_REGS,
    QEMU_PLUGIN_CB_RW_REGS,
};
enum qemu_plugin_op {
    QEMU_PLUGIN_INLINE_ADD_U64,
};
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id,
                                               struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index,
                                            void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id,
                                           qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb,
                                                 size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags,
                                            void *userdata);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op,
                                                void *ptr, uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id,
                                    qemu_plugin_udata_cb_t cb, void *userdata);
void qemu_plugin_outs(const char *string);
/* ---- end of qemu-plugin.h subset ---- */

QEMU_PLUGIN_EXPORT int qemu_plugin_version = 1;

#define MAX_SEGMENTS 64
/* Profiled code addresses: [0, PROFILE_LIMIT), Thumb instructions 2-aligned. */
#define PROFILE_LIMIT 0x100000u
#define PROFILE_SLOTS (PROFILE_LIMIT / 2)

static uint64_t begin_addr, end_addr;
static uint64_t all_insns;      /* bumped inline by every instruction */
static uint64_t seg_start;
static bool inside;
static uint64_t begins, ends, total;
static uint64_t segments[MAX_SEGMENTS];
static size_t n_segments;
static uint64_t max_count;  /* the largest segment, over all of them */
static size_t max_at;
static uint64_t tail_from;  /* `tail_from=N`: also the largest from segment N on */
static uint64_t tail_max;
static size_t tail_at;
static const char *profile_path;
static uint64_t profile_segment = 1;
static uint64_t *pc_counts; /* live per-address counters */
static uint64_t *pc_snap;   /* at open: copy; at close: the segment's delta */
static bool profiled;

static void on_begin(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    (void)udata;
    begins++;
    if (!inside) {
        inside = true;
        seg_start = all_insns;
        if (pc_counts && n_segments == profile_segment) {
            memcpy(pc_snap, pc_counts, PROFILE_SLOTS * sizeof *pc_counts);
        }
    }
}

static void on_end(unsigned int vcpu, void *udata)
{
    (void)vcpu;
    (void)udata;
    ends++;
    if (inside) {
        uint64_t n = all_insns - seg_start;
        inside = false;
        total += n;
        if (pc_counts && n_segments == profile_segment) {
            for (size_t i = 0; i < PROFILE_SLOTS; i++) {
                pc_snap[i] = pc_counts[i] - pc_snap[i];
            }
            profiled = true;
        }
        if (n_segments < MAX_SEGMENTS) {
            segments[n_segments] = n;
        }
        if (n > max_count) {
            max_count = n;
            max_at = n_segments;
        }
        if (tail_from > 0 && n_segments >= tail_from && n > tail_max) {
            tail_max = n;
            tail_at = n_segments;
        }
        n_segments++;
    }
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t va = qemu_plugin_insn_vaddr(insn) & ~(uint64_t)1;
        /* Marker callbacks first, so the snapshot is taken before this
         * instruction's own increment: begin's first insn is counted, end's
         * first insn is not. */
        if (va == begin_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin,
                                                   QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        if (va == end_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end,
                                                   QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                   &all_insns, 1);
        if (pc_counts && va < PROFILE_LIMIT) {
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                       &pc_counts[va / 2], 1);
        }
    }
}

static void at_exit(qemu_plugin_id_t id, void *udata)
{
    (void)id;
    (void)udata;
    char line[160];
    for (size_t i = 0; i < n_segments && i < MAX_SEGMENTS; i++) {
        snprintf(line, sizeof line, "insn_count: segment=%zu count=%" PRIu64 "\n",
                 i, segments[i]);
        qemu_plugin_outs(line);
    }
    snprintf(line, sizeof line,
             "insn_count: segments=%zu total=%" PRIu64 " begins=%" PRIu64
             " ends=%" PRIu64 " all=%" PRIu64 "%s\n",
             n_segments, total, begins, ends, all_insns,
             inside ? " (a segment was still open at exit)" : "");
    qemu_plugin_outs(line);
    snprintf(line, sizeof line, "insn_count: max=%" PRIu64 " segment=%zu\n", max_count,
             max_at);
    qemu_plugin_outs(line);
    if (tail_from > 0) {
        snprintf(line, sizeof line,
                 "insn_count: tail_from=%" PRIu64 " max=%" PRIu64 " segment=%zu\n", tail_from,
                 tail_max, tail_at);
        qemu_plugin_outs(line);
    }
    if (pc_counts) {
        FILE *f = profiled ? fopen(profile_path, "w") : NULL;
        if (f) {
            for (size_t i = 0; i < PROFILE_SLOTS; i++) {
                if (pc_snap[i]) {
                    fprintf(f, "0x%zx %" PRIu64 "\n", i * 2, pc_snap[i]);
                }
            }
            fclose(f);
        }
        snprintf(line, sizeof line, "insn_count: profile segment=%" PRIu64 " %s\n",
                 profile_segment, f ? "written" : "NOT written (segment missing or file error)");
        qemu_plugin_outs(line);
    }
}

static bool parse_addr(const char *arg, const char *key, uint64_t *out)
{
    size_t k = strlen(key);
    if (strncmp(arg, key, k) != 0 || arg[k] != '=') {
        return false;
    }
    char *endp = NULL;
    unsigned long long v = strtoull(arg + k + 1, &endp, 0);
    if (endp == arg + k + 1 || *endp != '\0') {
        return false;
    }
    *out = (uint64_t)v & ~(uint64_t)1;
    return true;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id,
                                           const qemu_info_t *info, int argc,
                                           char **argv)
{
    (void)info;
    bool have_begin = false, have_end = false;
    for (int i = 0; i < argc; i++) {
        if (parse_addr(argv[i], "begin", &begin_addr)) {
            have_begin = true;
        } else if (parse_addr(argv[i], "end", &end_addr)) {
            have_end = true;
        } else if (strncmp(argv[i], "profile=", 8) == 0 && argv[i][8] != '\0') {
            profile_path = argv[i] + 8;
        } else if (strncmp(argv[i], "tail_from=", 10) == 0) {
            tail_from = strtoull(argv[i] + 10, NULL, 0);
        } else if (strncmp(argv[i], "profile_segment=", 16) == 0) {
            profile_segment = strtoull(argv[i] + 16, NULL, 0);
        } else {
            fprintf(stderr,
                    "insn_count: bad argument '%s' (want begin=0x..,end=0x..[,profile=PATH]"
                    "[,profile_segment=N])\n",
                    argv[i]);
            return -1;
        }
    }
    if (!have_begin || !have_end || begin_addr == end_addr) {
        fprintf(stderr, "insn_count: need distinct begin=ADDR and end=ADDR\n");
        return -1;
    }
    if (profile_path) {
        pc_counts = calloc(PROFILE_SLOTS, sizeof *pc_counts);
        pc_snap = calloc(PROFILE_SLOTS, sizeof *pc_snap);
        if (!pc_counts || !pc_snap) {
            fprintf(stderr, "insn_count: out of memory for the profile\n");
            return -1;
        }
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
