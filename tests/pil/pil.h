/*
 * Minimal harness for processor-in-the-loop programs.
 *
 * The same C program is built twice: for rv32 (run under qemu-system-riscv32 with
 * semihosting; exit code = test result) and for the host. Each program:
 *   - checks behaviour with PIL_CHECK (a failure prints the location and makes the
 *     program exit non-zero at the end),
 *   - prints results with pil_result_*(): lines "= <name> <value>" that the
 *     ".identical" test requires to be equal on both machines,
 *   - may print informational lines with pil_info(): "# ..." (not compared), e.g.
 *     instruction counts, which only the rv32 build measures.
 */
#ifndef SKUBA_PIL_H
#define SKUBA_PIL_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Records a failed check (file, line, expression). */
void pil_fail(const char *file, int line, const char *expr);
#define PIL_CHECK(cond) ((cond) ? (void)0 : pil_fail(__FILE__, __LINE__, #cond))

/* Prints "= <name> <value>" (value in decimal / hexadecimal). */
void pil_result_i32(const char *name, int32_t value);
void pil_result_u32hex(const char *name, uint32_t value);
/* Prints "# <text>". */
void pil_info(const char *text);
void pil_info_u32(const char *name, uint32_t value);

/* Returns 0 when every check passed, 1 otherwise; prints a summary line. */
int pil_finish(void);

/* Retired-instruction counter (minstret, low 32 bits). Exact and repeatable under
 * qemu with -icount shift=0. Returns 0 on the host, where instructions are not
 * counted. Use the difference of two readings; it wraps modulo 2^32. */
static inline uint32_t pil_instret(void)
{
#if defined(__riscv)
    uint32_t v;
    __asm__ volatile("csrr %0, minstret" : "=r"(v));
    return v;
#else
    return 0u;
#endif
}

/* True on the rv32 guest, where pil_instret() counts. */
static inline bool pil_counts_instructions(void)
{
#if defined(__riscv)
    return true;
#else
    return false;
#endif
}

/* 32-bit FNV-1a over bytes, to fold many outputs into one compared result line. */
typedef struct {
    uint32_t h;
} pil_digest_t;
static inline void pil_digest_init(pil_digest_t *d) { d->h = 2166136261u; }
static inline void pil_digest_u8(pil_digest_t *d, uint8_t b) { d->h = (d->h ^ b) * 16777619u; }
static inline void pil_digest_u32(pil_digest_t *d, uint32_t v)
{
    for (int i = 0; i < 4; ++i) {
        pil_digest_u8(d, (uint8_t)(v >> (8 * i)));
    }
}

#ifdef __cplusplus
}
#endif

#endif
