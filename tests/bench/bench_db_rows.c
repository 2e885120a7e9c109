/* bench_db_rows.c: what reading a gamma query's /h2 rows costs (ewdls_db_read_rows;
 * docs/database.md "Layout", docs/query.md "Cost").
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_db_rows && build/bench/bench_db_rows FILE [N]
 *
 * FILE (e.g. tables/ewdls.h5) must have the five /h2 grids.  One series
 * reads, as `ewdls-query gamma --kd 1` does, the 8 kd slices of the stencil's window (rows
 * 6..13, src/gamma/gamma.c kd_weights) of each of the five grids: 40 chunks.  Prints the
 * shortest CPU time of N series (default 20) and the bytes read into memory.  The program
 * uses the public API only, so the same file builds against an older tree (to compare
 * ewdls_db_read_rows before and after a change). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ewdls_db.h"
#include "ewdls_status.h"

static double cpu_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  static const char *const grids[5] = {"/h2/H_par", "/h2/H_perp", "/h2/H_I", "/h2/H_R", "/h2/S2_dist"};
  if (argc < 2) { /* `make bench` runs it without arguments */
    printf("usage: bench_db_rows FILE [N]\n");
    return EXIT_SUCCESS;
  }
  const char *path = argv[1];
  const int n = argc > 2 ? atoi(argv[2]) : 20;
  const size_t first = 6, rows = 8; /* kd = 1 on the shipped kd axis: the stencil's window */
  ewdls_status_init();
  ewdls_db *db = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank = 0;
  if (ewdls_db_open(path, &db) || ewdls_db_shape(db, grids[0], dims, &rank) || rank != 3 || dims[0] < first + rows) {
    fprintf(stderr, "bench_db_rows: %s: %s\n", path, ewdls_status_message());
    ewdls_db_close(db);
    return EXIT_FAILURE;
  }
  const size_t row = dims[1] * dims[2];
  double *buf = malloc(rows * row * sizeof *buf), best = 1e300, sum = 0.0;
  for (int k = 0; buf && k < n; k++) {
    const double t0 = cpu_ms();
    for (int g = 0; g < 5; g++)
      if (ewdls_db_read_rows(db, grids[g], first, rows, buf)) {
        fprintf(stderr, "bench_db_rows: %s\n", ewdls_status_message());
        free(buf);
        ewdls_db_close(db);
        return EXIT_FAILURE;
      }
    const double t = cpu_ms() - t0;
    if (t < best) best = t;
    sum += buf[row / 2]; /* the data are used */
  }
  printf("read_rows: 5 grids x %zu rows (%zu bytes): best %.3f ms CPU of %d series (check %.6g)\n", rows,
         5 * rows * row * sizeof *buf, best, n, sum);
  free(buf);
  ewdls_db_close(db);
  return EXIT_SUCCESS;
}
