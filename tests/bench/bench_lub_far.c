/* bench_lub_far.c: size of the sphere-sphere lubrication correction far from contact
 * (docs/hydrodynamics.md "Far pairs"; src/mobility/pair_mobility.c, PAIR_LUB_SKIP).
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_lub_far && build/bench/bench_lub_far
 *
 * The correction zeta2^exact(s) - zeta2^(L)(s) is the multipole truncation error of the
 * free two-sphere friction at order L (Jeffrey & Onishi's exact functions against the
 * solver's own line-of-centres solve).  Printed: its largest entry (units 6 pi eta a^k)
 * at centre distances s, for L = 2 .. 12; where it is below the rounding of an O(1) entry
 * (2^-53 = 1.1e-16) adding it changes nothing but the rounding.
 */
#include <math.h>
#include <stdio.h>

#include "ewdls_pair.h"
#include "ewdls_twosphere.h"
#include "pair_internal.h"

extern void openblas_set_num_threads(int) __attribute__((weak));

int main(void) {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  ewdls_twosphere_workspace *tw = NULL;
  if (ewdls_twosphere_alloc(0, &tw)) return 1;
  const double sv[] = {4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 32};
  const int nsv = (int)(sizeof sv / sizeof *sv);
  printf("max |zeta2^exact - zeta2^(L)| (units 6 pi eta a^k) at centre distance s\n%4s", "L");
  for (int i = 0; i < nsv; i++) printf(" %9.0f", sv[i]);
  printf("\n");
  for (int L = 2; L <= 12; L++) {
    ewdls_pair_workspace *ws = NULL;
    if (ewdls_pair_workspace_alloc_shared(L, tw, &ws)) return 1;
    printf("%4d", L);
    for (int i = 0; i < nsv; i++) {
      /* line of centres at 35 degrees to the vertical: every block of the 12 x 12 is filled */
      const double th = 35.0 * M_PI / 180.0, s = sv[i];
      const double rho = s * sin(th), dz = s * cos(th);
      double ml[12][12], R[144];
      const double r[3] = {rho, 0.0, dz};
      if (pair_friction_raw(ws, PAIR_GEOM_TWO_FREE, 2.0, 2.0 + dz, rho, ml) ||
          ewdls_twosphere_matrices(tw, r, R, NULL))
        return 1;
      static const int blk[4] = {0, 2, 1, 3}; /* theirs (U1, U2, Om1, Om2), ours (U1, Om1, U2, Om2) */
      double mx = 0.0;
      for (int bi = 0; bi < 4; bi++)
        for (int bj = 0; bj < 4; bj++)
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
              const double d = fabs(R[(3 * blk[bi] + a) * 12 + 3 * blk[bj] + b] - ml[3 * bi + a][3 * bj + b]);
              if (d > mx) mx = d;
            }
      printf(" %9.1e", mx);
    }
    printf("\n");
    ewdls_pair_workspace_free(ws);
  }
  ewdls_twosphere_free(tw);
  return 0;
}
