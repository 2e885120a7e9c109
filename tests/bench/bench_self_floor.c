/* bench_self_floor.c: the rounding floor of the self part at the largest gap
 * (docs/accuracy.md §5, docs/hydrodynamics.md "Convergence and cost").
 *
 * Build and run (never part of ctest):
 *   cmake --build build --target bench_self_floor && build/bench/bench_self_floor
 *
 * 1. Mean |mu11(8) - mu11(6)| (the order step, units mu0) of the sphere at z1 = 201 over
 *    random positions of its neighbour (fixed seed) in three bands of centre distance s: where
 *    the true step is far below rounding, this is the rounding noise of an O(1) mobility.
 * 2. The standard preset's self-part terms at gap 200 (z1 = 201; fine rule 12/12/12, coarse
 *    8/8/8, order 8 with 6 embedded, as gen/stage_self.c): Delta_par, Delta_perp, the
 *    quadrature term |fine - coarse| and the truncation term |coarse(8) - coarse(6)| of the
 *    stored estimate, and the largest rule weight (the far shell's s^3).
 * 3. On the coarse rule: the embedded order step |c8 - c6| of the estimate, the step to a
 *    separate order-6 solve (the estimator of solver v2) and the differences to separate
 *    orders 10, 12, 16 (the actual truncation error of order 8).
 * Parts 1 and 2 with the integrand formed two ways: "direct", the neighbour's part dmu11 of the
 * solver (solver v5, docs/derivations/pair.md §10, what gen/stage_self.c integrates), and
 * "difference", mu11 - f(gap) (what it integrated before v5).
 * Run against two libraries (LD_LIBRARY_PATH or a second build) to compare solvers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ewdls_pair.h"
#include "ewdls_self.h"
#include "ewdls_wall.h"

/* OpenBLAS, when it is the CBLAS: one BLAS thread, as in ewdls-gen (gen/main.c). */
extern void openblas_set_num_threads(int) __attribute__((weak));

/* Delta_par, Delta_perp of rule rl at the order of ws (low = 0: ewdls_pair_mobility, which is
 * bitwise the order-L result of the embedded solve) or at its embedded order 6 (low = 1), from
 * dmu11 (direct = 1) or from mu11 - f (direct = 0); wmax (may be NULL): the largest weight. */
static int reduce(ewdls_pair_workspace *ws, const ewdls_self_rule *rl, int low, int direct, double fpa, double fpe,
                  double *dpar, double *dperp, double *wmax) {
  double *g = malloc(2 * rl->n * sizeof *g);
  if (!g) return 1;
  if (wmax) *wmax = 0.0;
  for (size_t j = 0; j < rl->n; j++) {
    ewdls_pair_result r, rl6;
    if (low ? ewdls_pair_mobility_embedded(ws, rl->z1, rl->z2[j], rl->rho[j], NULL, 6, &r, &rl6)
            : ewdls_pair_mobility(ws, rl->z1, rl->z2[j], rl->rho[j], NULL, &r)) {
      free(g);
      return 1;
    }
    const ewdls_pair_result *p = low ? &rl6 : &r;
    const double(*m)[3] = direct ? p->dmu11 : p->mu11;
    const double fa = direct ? 0.0 : fpa, fe = direct ? 0.0 : fpe;
    g[j] = 0.5 * (m[0][0] + m[1][1]) - fa; /* the integrands of gen/stage_self.c */
    g[rl->n + j] = m[2][2] - fe;
    if (wmax && fabs(rl->w[j]) > *wmax) *wmax = fabs(rl->w[j]);
  }
  ewdls_self_reduce(rl, g, g + rl->n, dpar, dperp);
  free(g);
  return 0;
}

int main(int argc, char **argv) {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  /* optional argument: the gap of part 2 (default 200; part 1 always at z1 = 201) */
  const double gap2 = argc > 1 ? atof(argv[1]) : 200.0;
  const double z1 = 201.0;
  ewdls_pair_workspace *ws = NULL;
  if (ewdls_pair_workspace_alloc(8, &ws)) return 1;
  printf("order step mu11(8) - mu11(6) of the sphere at z1 = %g, neighbour at random positions\n", z1);
  printf("%14s %6s %14s %14s %14s %14s\n", "s band", "n", "direct |xx|", "direct |zz|", "diff. |xx|", "diff. |zz|");
  const double smax[3] = {100.0, 400.0, 1500.0};
  for (int b = 0; b < 3; b++) {
    srand(7);
    double sx = 0.0, sz = 0.0, dx = 0.0, dz = 0.0;
    int n = 0;
    for (int i = 0; i < 400; i++) {
      const double z2 = 1.0 + (z1 + smax[b]) * rand() / RAND_MAX, rho = smax[b] * rand() / RAND_MAX;
      const double s = hypot(rho, z2 - z1);
      if (s < 0.3 * smax[b] || s > smax[b]) continue;
      ewdls_pair_result r, r6;
      const int swap = z2 < z1; /* the solver wants z1 <= z2: sphere 1 is then the other one */
      if (ewdls_pair_mobility_embedded(ws, swap ? z2 : z1, swap ? z1 : z2, rho, NULL, 6, &r, &r6)) return 1;
      const double(*a)[3] = swap ? r.mu22 : r.mu11, (*c)[3] = swap ? r6.mu22 : r6.mu11;
      const double(*da)[3] = swap ? r.dmu22 : r.dmu11, (*dc)[3] = swap ? r6.dmu22 : r6.dmu11;
      sx += fabs(a[0][0] - c[0][0]);
      sz += fabs(a[2][2] - c[2][2]);
      dx += fabs(da[0][0] - dc[0][0]);
      dz += fabs(da[2][2] - dc[2][2]);
      n++;
    }
    printf("   [%4.0f, %4.0f] %6d %14.3e %14.3e %14.3e %14.3e\n", 0.3 * smax[b], smax[b], n, dx / n, dz / n, sx / n,
           sz / n);
  }
  const double gap = gap2, z1s = 1.0 + gap2;
  ewdls_self_rule_size fine = {12, 12, 12}, coarse = {8, 8, 8}; /* the standard preset, gen/stage_self.c */
  ewdls_self_rule *rf = NULL, *rc = NULL;
  ewdls_result fpa, fpe;
  if (ewdls_self_rule_alloc(z1s, &fine, &rf) || ewdls_self_rule_alloc(z1s, &coarse, &rc) ||
      ewdls_wall_fpar_gap(gap, &fpa) || ewdls_wall_fperp_gap(gap, &fpe))
    return 1;
  printf("\nself part at gap %g (standard rules: %zu fine, %zu coarse nodes)\n", gap, rf->n, rc->n);
  printf("%12s %6s %18s %12s %12s\n", "integrand", "", "Delta (fine, L=8)", "|fine-coarse|", "|c8-c6|");
  double wmax = 0.0;
  for (int direct = 1; direct >= 0; direct--) {
    double f[2], c8[2], c6[2], w1, w2, w3;
    if (reduce(ws, rf, 0, direct, fpa.val, fpe.val, &f[0], &f[1], &w1) ||
        reduce(ws, rc, 0, direct, fpa.val, fpe.val, &c8[0], &c8[1], &w2) ||
        reduce(ws, rc, 1, direct, fpa.val, fpe.val, &c6[0], &c6[1], &w3))
      return 1;
    wmax = fmax(w1, w2);
    const char *name = direct ? "direct" : "difference";
    printf("%12s %6s %18.10f %12.2e %12.2e\n", name, "par", f[0], fabs(f[0] - c8[0]), fabs(c8[0] - c6[0]));
    printf("%12s %6s %18.10f %12.2e %12.2e\n", name, "perp", f[1], fabs(f[1] - c8[1]), fabs(c8[1] - c6[1]));
  }
  /* the sum of the weights: what a per-height constant in the integrand is multiplied by */
  double wsum = 0.0;
  for (size_t j = 0; j < rf->n; j++) wsum += rf->w[j];
  printf("largest rule weight %.2e, sum of the fine rule's weights %.2e\n", wmax, wsum);
  /* 3. The truncation term against separate solves on the coarse rule: the embedded order 6
   * (the generator's estimate), a separate order-6 solve on its own grid (the estimator before
   * solver v3), and the actual error of order 8 against separate orders 10, 12, 16. */
  {
    double c8[2], c6[2];
    if (reduce(ws, rc, 0, 1, 0.0, 0.0, &c8[0], &c8[1], NULL) || reduce(ws, rc, 1, 1, 0.0, 0.0, &c6[0], &c6[1], NULL))
      return 1;
    const int ord[4] = {6, 10, 12, 16};
    double so[4][2];
    for (int k = 0; k < 4; k++) {
      ewdls_pair_workspace *w = NULL;
      if (ewdls_pair_workspace_alloc(ord[k], &w) || reduce(w, rc, 0, 1, 0.0, 0.0, &so[k][0], &so[k][1], NULL)) return 1;
      ewdls_pair_workspace_free(w);
    }
    printf("\ncoarse rule, |Delta(8) - Delta(L)|: %10s %10s %10s %10s %10s\n", "L=6 emb", "L=6", "L=10", "L=12", "L=16");
    for (int c = 0; c < 2; c++)
      printf("%35s %10.2e %10.2e %10.2e %10.2e %10.2e\n", c ? "perp" : "par", fabs(c8[c] - c6[c]), fabs(c8[c] - so[0][c]),
             fabs(c8[c] - so[1][c]), fabs(c8[c] - so[2][c]), fabs(c8[c] - so[3][c]));
  }
  ewdls_self_rule_free(rf);
  ewdls_self_rule_free(rc);
  ewdls_pair_workspace_free(ws);
  return 0;
}
