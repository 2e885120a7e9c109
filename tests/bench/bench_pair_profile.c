/* bench_pair_profile.c: one order of ewdls_pair_mobility, repeated, for a profiler; or its
 * results in %a for a bitwise comparison of two builds.
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_pair_profile
 *   perf record -D 1500 -o pair.data build/bench/bench_pair_profile 8 1500 && perf report -i pair.data
 *     (N calls at order L, lubrication corrections included, cycling through bench_pair's
 *     near, mid and far configurations, as bench_pair's timing does; -D 1500 leaves out the
 *     ~1 s of workspace allocation, the exact two-sphere tables)
 *   build/bench/bench_pair_profile 8 dump > a.txt
 *     (mu11, mu12, mu22 in %a at six configurations, corrected and uncorrected: `cmp` or diff
 *     the files of two builds)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ewdls_pair.h"

/* OpenBLAS, when it is the CBLAS: one BLAS thread, as in ewdls-gen (gen/main.c). */
extern void openblas_set_num_threads(int) __attribute__((weak));

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: bench_pair_profile L N | L dump\n");
    return 2;
  }
  const int L = atoi(argv[1]), dump = strcmp(argv[2], "dump") == 0, n = dump ? 0 : atoi(argv[2]);
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  ewdls_pair_workspace *w = NULL;
  if (ewdls_pair_workspace_alloc(L, &w)) return 1;
  /* bench_pair's three configurations, then three more: large rho, z1 > z2, far from the wall */
  const double cfg[6][3] = {{1.01, 1.01, 2.01}, {1.5, 2.5, 3.0}, {4.0, 6.0, 8.0},
                            {1.2, 3.7, 0.5},    {2.0, 1.3, 5.5}, {10.0, 12.0, 30.0}};
  ewdls_pair_result r;
  for (int k = 0; k < (dump ? 12 : n); k++) {
    const int c = dump ? k / 2 : k % 3;
    ewdls_pair_options o = {dump ? k % 2 : 1, 1};
    if (ewdls_pair_mobility(w, cfg[c][0], cfg[c][1], cfg[c][2], &o, &r)) return 1;
    if (!dump) continue;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        printf("%d %d mu11 %d%d %a\n%d %d mu12 %d%d %a\n%d %d mu22 %d%d %a\n", c, k % 2, i, j, r.mu11[i][j], c,
               k % 2, i, j, r.mu12[i][j], c, k % 2, i, j, r.mu22[i][j]);
  }
  ewdls_pair_workspace_free(w);
  return 0;
}
