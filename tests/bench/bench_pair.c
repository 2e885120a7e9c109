/* bench_pair.c: time per configuration and measured accuracy of ewdls_pair_mobility.
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_pair && build/bench/bench_pair [Lref]
 *
 * For L = 4, 6, 8, 10, 12, 16: CPU time per configuration (process CPU time of this
 * one-threaded program with one BLAS thread: on a shared machine it is not inflated by
 * waiting, as wall-clock time is; after planning; lubrication corrections included) and the
 * largest absolute deviation of the 15 printed mobility components (units mu0)
 * from the reference order Lref (default 24), with and without the lubrication
 * correction, at a near-contact (z1 = z2 = 1.01, rho = 2.01), a mid-range
 * (z1 = 1.5, z2 = 2.5, rho = 3) and a far (z1 = 4, z2 = 6, rho = 8) configuration.
 * Last column: CPU time per call when every call meets a new height z2 (the generator's
 * self part), so the per-height blocks (self image, sphere-wall correction) are computed
 * each time: 40 calls at z1 = 2, z2 = 1.05 + 0.013 k, rho = 2.5 + 0.01 k.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ewdls_pair.h"

/* OpenBLAS, when it is the CBLAS: one BLAS thread, as in ewdls-gen (gen/main.c). */
extern void openblas_set_num_threads(int) __attribute__((weak));

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void flat(const ewdls_pair_result *r, double v[15]) {
  const double(*blk[3])[3] = {(const double(*)[3])r->mu11, (const double(*)[3])r->mu22,
                              (const double(*)[3])r->mu12};
  for (int b = 0; b < 3; b++) {
    v[5 * b + 0] = blk[b][0][0];
    v[5 * b + 1] = blk[b][1][1];
    v[5 * b + 2] = blk[b][2][2];
    v[5 * b + 3] = blk[b][0][2];
    v[5 * b + 4] = blk[b][2][0];
  }
}

int main(int argc, char **argv) {
  const int Lref = argc > 1 ? atoi(argv[1]) : 24;
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  const double cfg[3][3] = {{1.01, 1.01, 2.01}, {1.5, 2.5, 3.0}, {4.0, 6.0, 8.0}};
  const char *name[3] = {"near (1.01, 1.01, 2.01)", "mid (1.5, 2.5, 3)", "far (4, 6, 8)"};
  double ref[2][3][15];
  ewdls_pair_workspace *w = NULL;
  if (ewdls_pair_workspace_alloc(Lref, &w)) return 1;
  for (int lub = 0; lub < 2; lub++)
    for (int c = 0; c < 3; c++) {
      ewdls_pair_options o = {lub, 1};
      ewdls_pair_result r;
      if (ewdls_pair_mobility(w, cfg[c][0], cfg[c][1], cfg[c][2], &o, &r)) return 1;
      flat(&r, ref[lub][c]);
    }
  ewdls_pair_workspace_free(w);
  printf("reference order L = %d; errors: max |mu - mu_ref| over the 15 components (units mu0)\n", Lref);
  printf("%3s %10s | %-24s | %-24s | %-24s | %s\n", "L", "cpu ms", name[0], name[1], name[2], "new heights");
  printf("%3s %10s | %11s %12s | %11s %12s | %11s %12s | %s\n", "", "", "corrected", "uncorrected", "corrected",
         "uncorrected", "corrected", "uncorrected", "cpu ms");
  const int Ls[] = {4, 6, 8, 10, 12, 16};
  for (size_t il = 0; il < sizeof Ls / sizeof *Ls; il++) {
    ewdls_pair_workspace *ws = NULL;
    if (ewdls_pair_workspace_alloc(Ls[il], &ws)) return 1;
    double err[2][3], t_total = 0.0;
    int nrep = Ls[il] <= 10 ? 20 : 3;
    for (int lub = 0; lub < 2; lub++)
      for (int c = 0; c < 3; c++) {
        ewdls_pair_options o = {lub, 1};
        ewdls_pair_result r;
        double t0 = now();
        for (int k = 0; k < (lub ? nrep : 1); k++)
          if (ewdls_pair_mobility(ws, cfg[c][0], cfg[c][1], cfg[c][2], &o, &r)) return 1;
        if (lub) t_total += (now() - t0) / nrep;
        double v[15];
        flat(&r, v);
        err[lub][c] = 0.0;
        for (int k = 0; k < 15; k++) err[lub][c] = fmax(err[lub][c], fabs(v[k] - ref[lub][c][k]));
      }
    double t_new = now();
    for (int k = 0; k < 40; k++) {
      ewdls_pair_result r;
      if (ewdls_pair_mobility(ws, 2.0, 1.05 + 0.013 * k, 2.5 + 0.01 * k, NULL, &r)) return 1;
    }
    t_new = (now() - t_new) / 40;
    printf("%3d %10.1f | %11.1e %12.1e | %11.1e %12.1e | %11.1e %12.1e | %6.1f\n", Ls[il], 1e3 * t_total / 3, err[1][0],
           err[0][0], err[1][1], err[0][1], err[1][2], err[0][2], 1e3 * t_new);
    fflush(stdout);
    ewdls_pair_workspace_free(ws);
  }
  return 0;
}
