/* steps.c: see steps.h. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "steps.h"

#include <stdarg.h>
#include <stdio.h>
#include <time.h>

static gen_step run;          /* gen_steps_start */
static double counted_wall;   /* wall seconds of the steps printed since */

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void gen_step_begin(gen_step *st) {
  st->wall = clock_s(CLOCK_MONOTONIC);
  st->cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID);
}

void gen_steps_start(void) {
  gen_step_begin(&run);
  counted_wall = 0.0;
}

/* fmt is the callers' printf format (their attribute checks it at every call site) */
__attribute__((format(printf, 1, 0))) static void print_line(const char *fmt, va_list ap, const char *times_note,
                                                            double wall, double cpu) {
  char name[256];
  vsnprintf(name, sizeof name, fmt, ap);
  /* milliseconds: the short steps (a small scene's writing) are not all zero */
  fprintf(stderr, "ewdls-gen: time %s%s: wall %.3f s, cpu %.3f s\n", name, times_note, wall, cpu);
}

void gen_step_end(const gen_step *st, const gen_step_sum *excl, const char *fmt, ...) {
  double wall = clock_s(CLOCK_MONOTONIC) - st->wall, cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - st->cpu;
  if (excl) wall -= excl->wall, cpu -= excl->cpu;
  va_list ap;
  va_start(ap, fmt);
  print_line(fmt, ap, "", wall, cpu);
  va_end(ap);
  counted_wall += wall;
}

void gen_step_add(const gen_step *st, gen_step_sum *sum) {
  sum->n++;
  sum->wall += clock_s(CLOCK_MONOTONIC) - st->wall;
  sum->cpu += clock_s(CLOCK_PROCESS_CPUTIME_ID) - st->cpu;
}

void gen_step_print_sum(const gen_step_sum *sum, const char *fmt, ...) {
  if (!sum->n) return;
  char note[48];
  snprintf(note, sizeof note, " (%zu time%s)", sum->n, sum->n == 1 ? "" : "s");
  va_list ap;
  va_start(ap, fmt);
  print_line(fmt, ap, note, sum->wall, sum->cpu);
  va_end(ap);
  counted_wall += sum->wall;
}

void gen_step_print_background(double wall, double cpu, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  print_line(fmt, ap, " (in the background)", wall, cpu);
  va_end(ap);
}

void gen_steps_total(void) {
  const double wall = clock_s(CLOCK_MONOTONIC) - run.wall, cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - run.cpu;
  fprintf(stderr, "ewdls-gen: time total: wall %.3f s, cpu %.3f s\n", wall, cpu);
  fprintf(stderr, "ewdls-gen: time outside the steps: wall %.3f s\n", wall - counted_wall);
}
