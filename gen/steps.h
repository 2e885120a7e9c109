/* steps.h: wall and CPU time of every step of `ewdls-gen build` on stderr, beside the
 * progress lines (progress.h), so that a job log shows where the time goes, also
 * between the stages (cache saves, planning, writing; docs/accuracy.md §5, "Where the
 * time goes").  One line per step as it ends:
 *   ewdls-gen: time STEP: wall W s, cpu C s
 * CPU time is the process's (all threads, CLOCK_PROCESS_CPUTIME_ID), so cpu/wall is the
 * number of cores the step kept busy.  gen_steps_total's last lines give the whole run
 * and the part of it no step covered ("outside the steps"), so that nothing is hidden.
 * Not thread-safe: steps begin and end on the main thread. */
#ifndef GEN_STEPS_H
#define GEN_STEPS_H

#include <stddef.h>

typedef struct {
  double wall, cpu; /* seconds at the start (monotonic; process CPU) */
} gen_step;

/* Wall and CPU seconds summed over the repeated occurrences of one step (the periodic
 * cache saves of a mobility stage). */
typedef struct {
  size_t n;
  double wall, cpu;
} gen_step_sum;

/* The run's clock starts: every step printed until gen_steps_total counts towards it. */
void gen_steps_start(void);
void gen_step_begin(gen_step *st);
/* Print the step's line; its name is printf-style.  excl (may be NULL): time spent
 * inside the step by another step printed on its own (subtracted, not counted twice). */
void gen_step_end(const gen_step *st, const gen_step_sum *excl, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Add the time since st began to *sum, one occurrence (nothing printed). */
void gen_step_add(const gen_step *st, gen_step_sum *sum);
/* Print the line of a summed step, "name (N times)", if it occurred. */
void gen_step_print_sum(const gen_step_sum *sum, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Print the line of a step that ran on a thread of its own beside the others, "name (in
 * the background)": wall and that thread's CPU seconds; not counted towards the run (the
 * steps it overlapped are). */
void gen_step_print_background(double wall, double cpu, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* Print "time total" and "time outside the steps" since gen_steps_start. */
void gen_steps_total(void);

#endif
