/* test_pair_halfring.c: the half-ring projection of the wall images (pair_transform.c
 * pair_project_half, docs/derivations/pair.md §9) against the full-ring FFT projection
 * (pair_project) of the same fields.
 *
 * Fields: random values at the half nodes phi_k, k <= nph/2, of every ring, with the mirror
 * parity of each column's sector (sector 0: r and theta even in phi, phi odd; sector 1 the
 * reverse; an odd component vanishes at phi = 0 and pi), extended to the full ring by that
 * parity for pair_project.  Random values are not band-limited, so the comparison includes
 * every order up to nph/2 (what aliasing puts on m <= L is the same in both: both compute
 * the ring sums of the sampled values exactly, the FFT by another factorization).
 * Compared: every coefficient of each column's sector, and the other sector's coefficients of
 * pair_project, which the parity makes zero (pair_project_half sets them to zero).
 */
#include <stdlib.h>

#include "ewdls_test.h"
#include "pair_internal.h"

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xffffff) / (double)0x1000000 * 2.0 - 1.0;
}

static void compare(int L, int nth) {
  ewdls_pair_workspace *ws = pair_workspace_alloc_grid(L, nth);
  EWDLS_CHECK(ws != NULL, "workspace L = %d, nth = %d", L, nth);
  if (!ws) return;
  nth = ws->nth;
  const int nph = ws->nph, h = nph / 2, ncoef = 6 * (L + 1) * (L + 1);
  static const int sec[6] = {0, 0, 1, 1, 1, 0}; /* the column sectors of pair_solve.c project_add */
  const size_t full = (size_t)nth * nph, half = (size_t)(h + 1) * nth;
  double *val = malloc((size_t)6 * 3 * half * sizeof(double));
  double *coef = malloc((size_t)2 * 6 * ncoef * sizeof(double));
  unsigned seed = 12345u + (unsigned)L;
  for (int c = 0; c < 6; c++)
    for (int comp = 0; comp < 3; comp++) {
      const int odd = (sec[c] == 1) == (comp != 2);
      for (int k = 0; k <= h; k++)
        for (int i = 0; i < nth; i++)
          val[((size_t)(c * 3 + comp) * (h + 1) + k) * nth + i] = odd && (k == 0 || k == h) ? 0.0 : urand(&seed);
    }
  /* full rings, the layout of pair_project */
  for (int c = 0; c < 6; c++)
    for (int comp = 0; comp < 3; comp++) {
      const int odd = (sec[c] == 1) == (comp != 2);
      for (int i = 0; i < nth; i++)
        for (int k = 0; k < nph; k++) {
          const int kk = k <= h ? k : nph - k;
          const double v = val[((size_t)(c * 3 + comp) * (h + 1) + kk) * nth + i];
          ws->fin[(size_t)(c * 3 + comp) * full + (size_t)i * nph + k] = k > h && odd ? -v : v;
        }
    }
  double *outA[6], *outB[6];
  for (int c = 0; c < 6; c++) outA[c] = coef + (size_t)c * ncoef, outB[c] = coef + (size_t)(6 + c) * ncoef;
  pair_project(ws, 6, L, outA, NULL);
  /* half rings, the layout of pair_project_half */
  for (size_t j = 0; j < (size_t)6 * 3 * half; j++) ws->fin[j] = val[j];
  pair_project_half(ws, 6, L, outB, sec);
  double worst = 0.0, leak = 0.0, scale = 0.0;
  for (int c = 0; c < 6; c++)
    for (int t = 0; t < 3; t++)
      for (int cs = 0; cs < 2; cs++)
        for (int n = 1; n <= L; n++)
          for (int m = cs; m <= n; m++) {
            const int j = pair_cidx(L, t, cs, n, m);
            if (pair_sector(t, cs) == sec[c]) {
              worst = fmax(worst, fabs(outA[c][j] - outB[c][j]));
              scale = fmax(scale, fabs(outA[c][j]));
            } else {
              leak = fmax(leak, fabs(outA[c][j]));
              EWDLS_CHECK(outB[c][j] == 0.0, "L = %d: other sector's entry set to zero", L);
            }
          }
  /* each coefficient is a sum of nth nph ~ 10^2..10^3 terms of O(1) values times weights
   * ~ 4 pi / (nth nph): rounding ~1e-16 sqrt(terms) of the largest coefficient (O(1));
   * 1e-13 of the largest leaves two orders for the different factorizations of the ring sums */
  EWDLS_CHECK(worst <= 1e-13 * scale, "L = %d, nth = %d: half-ring vs FFT projection %.3g (largest %.3g)", L, nth,
              worst, scale);
  EWDLS_CHECK(leak <= 1e-13 * scale, "L = %d, nth = %d: the parity leaves the other sector empty: %.3g", L, nth,
              leak);
  free(val);
  free(coef);
  ewdls_pair_workspace_free(ws);
}

int main(void) {
  compare(8, 0);  /* the generator's order on the default grid (nth = 12, h = 12 even: a middle node) */
  compare(5, 0);  /* nth = 9: h = 9 odd, no middle node */
  compare(4, 11); /* a finer grid than the default, odd h */
  compare(13, 0); /* nth = 17: h odd, orders up to 13 */
  return ewdls_test_finish();
}
