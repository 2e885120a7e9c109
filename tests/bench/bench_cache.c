/* bench_cache.c: what one save of the generator's mobility-sample cache costs
 * (ewdls_cache_update, the checkpoint of ewdls-gen build), by size.
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_cache && build/bench/bench_cache [N [DIR]]
 *
 * N synthetic samples (default 737705, the standard database's count, docs/generator.md
 * "The mobility-sample cache"; values of full precision, so that deflate gains what it
 * gains on real samples, about 2.7:1) in DIR (default /tmp).  Wall and CPU seconds of:
 *   load      ewdls_cache_load of the file into an empty cache
 *   update/other  an update whose file another writer replaced: read it back, merge, write
 *   update/own    an update of the cache's own file, unchanged, with 1 % new samples:
 *                 written without reading it back (src/cache/cache.c, "sync")
 *   update/none   the same with nothing new: neither read nor written
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ewdls_cache.h"

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Entry i: distinct keys in the range of the generator's configurations, values smooth
 * in i with full-precision mantissas (like mobilities). */
static void entry(size_t i, ewdls_cache_key *k, ewdls_cache_value *v) {
  const double x = (double)i;
  *k = (ewdls_cache_key){1.0 + 1.0 / (x + 3.0), 2.0 + x / 7.0, 2.0 + x / 11.0, 4 + (int)(i % 2) * 2, 3, 1};
  double *p = &v->mu11[0][0];
  for (int c = 0; c < 36; c++) p[c] = 1.0 / (1.0 + x * 1e-3 + c) + 1e-9 * (double)(c * i % 97);
}

static void report(const char *what, double w0, double c0) {
  printf("%-14s wall %8.3f s  cpu %8.3f s\n", what, clock_s(CLOCK_MONOTONIC) - w0,
         clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0);
}

int main(int argc, char **argv) {
  const size_t n = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 737705;
  const char *dir = argc > 2 ? argv[2] : "/tmp";
  char path[4096];
  snprintf(path, sizeof path, "%s/bench_cache.%ld.h5", dir, (long)clock_s(CLOCK_MONOTONIC));
  ewdls_cache *mine, *other, *fresh;
  if (ewdls_cache_alloc("bench", &mine) || ewdls_cache_alloc("bench", &other) || ewdls_cache_alloc("bench", &fresh))
    return 1;
  ewdls_cache_key k;
  ewdls_cache_value v;
  const size_t extra = n / 100 + 1;
  for (size_t i = 0; i < n; i++) entry(i, &k, &v), ewdls_cache_insert(mine, &k, &v);
  for (size_t i = n; i < n + extra; i++) entry(i, &k, &v), ewdls_cache_insert(other, &k, &v);
  printf("# %zu samples, file %s\n", n, path);
  double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  if (ewdls_cache_update(mine, path, "bench", "0", "none")) return 1;
  report("first write", w0, c0);
  w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  if (ewdls_cache_load(fresh, path)) return 1;
  report("load", w0, c0);
  /* another writer replaces the file; then mine must read it back */
  if (ewdls_cache_update(other, path, "bench", "0", "none")) return 1;
  w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  if (ewdls_cache_update(mine, path, "bench", "0", "none")) return 1;
  report("update/other", w0, c0);
  for (size_t i = n + extra; i < n + 2 * extra; i++) entry(i, &k, &v), ewdls_cache_insert(mine, &k, &v);
  w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  if (ewdls_cache_update(mine, path, "bench", "0", "none")) return 1;
  report("update/own", w0, c0);
  w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
  if (ewdls_cache_update(mine, path, "bench", "0", "none")) return 1;
  report("update/none", w0, c0);
  printf("# %zu samples in the file\n", ewdls_cache_size(mine));
  remove(path);
  char lock[4200];
  snprintf(lock, sizeof lock, "%s.lock", path);
  remove(lock);
  ewdls_cache_free(mine), ewdls_cache_free(other), ewdls_cache_free(fresh);
  return 0;
}
