#include "pil.h"

#include <stdio.h>

/* Harness bookkeeping: the harness is test code, not firmware, and a program has one. */
static unsigned pil_failures;
static unsigned pil_results;

void pil_fail(const char *file, int line, const char *expr)
{
    ++pil_failures;
    printf("FAIL %s:%d: %s\n", file, line, expr);
}

void pil_result_i32(const char *name, int32_t value)
{
    ++pil_results;
    printf("= %s %ld\n", name, (long)value);
}

void pil_result_u32hex(const char *name, uint32_t value)
{
    ++pil_results;
    printf("= %s 0x%08lx\n", name, (unsigned long)value);
}

void pil_info(const char *text) { printf("# %s\n", text); }

void pil_info_u32(const char *name, uint32_t value) { printf("# %s %lu\n", name, (unsigned long)value); }

int pil_finish(void)
{
    printf("%s: %u failed checks, %u results (%s)\n", pil_failures ? "FAILED" : "PASSED", pil_failures,
           pil_results, pil_counts_instructions() ? "rv32" : "host");
    fflush(stdout);
    return pil_failures ? 1 : 0;
}
