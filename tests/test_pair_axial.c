/* test_pair_axial.c: the direct sphere-sphere blocks from the frame of the line of centres
 * (src/mobility/pair_axial.c, docs/derivations/pair.md §9).
 *  - the rotation matrices W^n of the real harmonics: exact at degree 1 (the rotation of a
 *    vector: h_10 ~ z, h_11^c ~ -x, h_11^s ~ -y), the identity at angle 0, orthogonal, and
 *    composing like rotations about one axis, W(a) W(b) = W(a + b);
 *  - the rotated axial block against a second method: the same coupling evaluated in the
 *    laboratory frame at every node of a fine grid and projected by the FFT-based
 *    projection (pair_transform.c), entry by entry, with no leak into the other sector;
 *  - the wall image of a sphere on itself from one meridian (pair_axial_block with z > 0)
 *    against the laboratory-frame evaluation at every node;
 *  - the two spheres without the wall solved in the laboratory frame with every order m
 *    (PAIR_GEOM_TWO_FREE_LAB, rotated blocks) equal the solve on the line of centres with
 *    m <= 1 (PAIR_GEOM_TWO_FREE) to rounding.
 */
#include <string.h>

#include "ewdls_test.h"
#include "pair_internal.h"

/* max_n max |W^n(a) W^n(b) - W^n(c)| over both mirror types (c = a + b), or, with b
 * NaN, max |W^n(a) W^n(a)^T - I|. */
static double rotation_defect(ewdls_pair_workspace *ws, double a, double b) {
  const int L = ws->L;
  const size_t sz = pair_rotation_size(L);
  double *Wa = malloc(sz * sizeof(double)), *Wb = malloc(sz * sizeof(double)), *Wc = malloc(sz * sizeof(double));
  pair_rotation_build(ws, cos(a), sin(a));
  memcpy(Wa, ws->rot, sz * sizeof(double));
  const int orth = isnan(b);
  if (!orth) {
    pair_rotation_build(ws, cos(b), sin(b));
    memcpy(Wb, ws->rot, sz * sizeof(double));
    pair_rotation_build(ws, cos(a + b), sin(a + b));
    memcpy(Wc, ws->rot, sz * sizeof(double));
  }
  memcpy(ws->rot, Wa, sz * sizeof(double));
  double worst = 0.0;
  for (int n = 1; n <= L; n++)
    for (int cs = 0; cs < 2; cs++)
      for (int i = cs; i <= n; i++)
        for (int j = cs; j <= n; j++) {
          double v = 0.0;
          for (int k = cs; k <= n; k++) {
            const double wik = pair_rotation_entry(ws, n, cs, i, k);
            if (orth) {
              v += wik * pair_rotation_entry(ws, n, cs, j, k);
            } else {
              memcpy(ws->rot, Wb, sz * sizeof(double));
              const double wkj = pair_rotation_entry(ws, n, cs, k, j);
              memcpy(ws->rot, Wa, sz * sizeof(double));
              v += wik * wkj;
            }
          }
          double want = orth ? (i == j) : 0.0;
          if (!orth) {
            memcpy(ws->rot, Wc, sz * sizeof(double));
            want = pair_rotation_entry(ws, n, cs, i, j);
            memcpy(ws->rot, Wa, sz * sizeof(double));
          }
          worst = fmax(worst, fabs(v - want));
        }
  free(Wa);
  free(Wb);
  free(Wc);
  return worst;
}

/* The direct block (image = 0) of source (0, 0, z1) on target (rho, 0, z2), or the wall image
 * of the sphere at (0, 0, z1) on itself (image = 1; z2, rho unused), in the laboratory frame:
 * the mode fields at every node of the target, projected (the laboratory-frame evaluation the
 * solver used before pair_axial.c).  lab[sec] is ns x ns (rows target, columns source);
 * returns the largest coefficient found in the wrong mirror sector. */
static double lab_block(ewdls_pair_workspace *ws, int image, double z1, double z2, double rho, double *lab[2]) {
  const int L = ws->L, ncoef = 6 * (L + 1) * (L + 1);
  const pair_index *ix = &ws->full;
  double *coef = calloc((size_t)6 * ncoef, sizeof(double)), *cp[6];
  for (int c = 0; c < 6; c++) cp[c] = coef + (size_t)c * ncoef;
  double complex *T = malloc((size_t)ws->ntab * sizeof(double complex));
  double leak = 0.0;
  for (int n = 1; n <= L; n++) {
    double w[5];
    pair_lamb_weights(n, &w[0], &w[1], &w[2], &w[3], &w[4]);
    for (int m = 0; m <= n; m++) {
      const double s = pair_real_scale(n, m);
      const int ncol = m == 0 ? 3 : 6;
      for (int q = 0; q < ws->nnode; q++) {
        const double *e = ws->er + 3 * q;
        double complex U[3][3];
        if (image) {
          const double h = z1 + e[2], d[3] = {e[0], e[1], -h - z1};
          pair_solid_table(d, ws->nmax, T);
          pair_mode_image(T, ws->nmax, d, h, n, m, U);
        } else {
          const double d[3] = {rho + e[0], e[1], z2 + e[2] - z1};
          pair_solid_table(d, ws->nmax, T);
          pair_mode_velocity(T, ws->nmax, d, n, m, U);
        }
        for (int c = 0; c < ncol; c++) {
          const int t = c % 3;
          double v[3];
          for (int k = 0; k < 3; k++) {
            const double complex u = t == PAIR_Z ? s * w[4] * U[2][k] : s * (w[2 * t] * U[0][k] + w[2 * t + 1] * U[1][k]);
            v[k] = c < 3 ? creal(u) : cimag(u);
          }
          pair_put_node(ws, c, q, v);
        }
      }
      pair_project(ws, ncol, L, cp, NULL);
      for (int c = 0; c < ncol; c++) {
        const int t = c % 3, cs = c / 3, sec = pair_sector(t, cs), ns = ix->ns[sec];
        const int col = pair_index_get(ix, sec, t, n, m);
        for (int t2 = 0; t2 < 3; t2++)
          for (int cs2 = 0; cs2 < 2; cs2++)
            for (int n2 = 1; n2 <= L; n2++)
              for (int m2 = cs2; m2 <= n2; m2++) {
                const double val = cp[c][pair_cidx(L, t2, cs2, n2, m2)];
                if (pair_sector(t2, cs2) != sec) {
                  leak = fmax(leak, fabs(val));
                  continue;
                }
                lab[sec][(size_t)pair_index_get(ix, sec, t2, n2, m2) * ns + col] = val;
              }
      }
    }
  }
  free(coef);
  free(T);
  return leak;
}

int main(void) {
  ewdls_status_init();

  /* W^n: exact values, identity, orthogonality, composition (L = 12, default grid). */
  {
    ewdls_pair_workspace *ws = pair_workspace_alloc_grid(12, 0);
    EWDLS_CHECK(ws != NULL, "workspace L = 12");
    if (!ws) return ewdls_test_finish();
    const double b = 0.7;
    pair_rotation_build(ws, cos(b), sin(b));
    /* h_10(R r) ~ -sin b x + cos b z = cos b h_10 + sin b h_11^c; h_11^c(R r) ~ -(cos b x + sin b z)
     * = cos b h_11^c - sin b h_10; h_11^s unchanged (y).  Rounding of a 16 x 32 node
     * quadrature of O(1) terms: 1e-14. */
    EWDLS_CHECK_ABS(pair_rotation_entry(ws, 1, 0, 0, 0), cos(b), 1e-14, "W1 (h10 <- h10)");
    EWDLS_CHECK_ABS(pair_rotation_entry(ws, 1, 0, 1, 0), sin(b), 1e-14, "W1 (h11c <- h10)");
    EWDLS_CHECK_ABS(pair_rotation_entry(ws, 1, 0, 0, 1), -sin(b), 1e-14, "W1 (h10 <- h11c)");
    EWDLS_CHECK_ABS(pair_rotation_entry(ws, 1, 0, 1, 1), cos(b), 1e-14, "W1 (h11c <- h11c)");
    EWDLS_CHECK_ABS(pair_rotation_entry(ws, 1, 1, 1, 1), 1.0, 1e-14, "W1 (h11s <- h11s)");
    /* identity at angle 0; orthogonality and composition at angles across (0, pi): products
     * of <= 13 entries each with quadrature rounding 1e-14 */
    EWDLS_CHECK(rotation_defect(ws, 0.0, 0.0) < 1e-13, "W(0) W(0) = W(0)");
    pair_rotation_build(ws, 1.0, 0.0);
    double id = 0.0;
    for (int n = 1; n <= 12; n++)
      for (int cs = 0; cs < 2; cs++)
        for (int i = cs; i <= n; i++)
          for (int j = cs; j <= n; j++) id = fmax(id, fabs(pair_rotation_entry(ws, n, cs, i, j) - (i == j)));
    EWDLS_CHECK(id < 1e-14, "W(0) = I: %.3g", id);
    const double ang[4] = {0.3, 1.2, M_PI / 2, 2.9};
    for (int k = 0; k < 4; k++) {
      const double dev = rotation_defect(ws, ang[k], NAN);
      EWDLS_CHECK(dev < 1e-13, "W(%g) orthogonal: %.3g", ang[k], dev);
      const double comp = rotation_defect(ws, ang[k], 0.45);
      EWDLS_CHECK(comp < 1e-13, "W(%g) W(0.45) = W(%g + 0.45): %.3g", ang[k], ang[k], comp);
    }
    ewdls_pair_workspace_free(ws);
  }

  /* The rotated axial block against the laboratory-frame evaluation, L = 6 on a fine grid
   * (nth = 40: the projection's aliasing of the neighbour's field, which falls off like
   * (1/s)^(nth) in the node count, is below rounding at s >= 2.5), both directions. */
  {
    const int L = 6;
    ewdls_pair_workspace *ws = pair_workspace_alloc_grid(L, 40);
    EWDLS_CHECK(ws != NULL, "workspace L = 6, nth = 40");
    if (!ws) return ewdls_test_finish();
    const double cfg[3][3] = {{1.5, 2.5, 2.2}, {2.0, 2.0, 3.0}, {1.2, 4.0, 0.5}};
    const pair_index *ix = &ws->full;
    const size_t n0 = (size_t)ix->ns[0], n1 = (size_t)ix->ns[1];
    double *lab[2] = {calloc(n0 * n0, sizeof(double)), calloc(n1 * n1, sizeof(double))};
    double *big[2] = {calloc(4 * n0 * n0, sizeof(double)), calloc(4 * n1 * n1, sizeof(double))};
    for (int c = 0; c < 3; c++) {
      const double z1 = cfg[c][0], z2 = cfg[c][1], rho = cfg[c][2];
      const double leak = lab_block(ws, 0, z1, z2, rho, lab);
      /* the axial block of source 1 on target 2, rotated, into zero 2ns x 2ns matrices */
      const double d[3] = {rho, 0.0, z2 - z1}, s = sqrt(d[0] * d[0] + d[2] * d[2]);
      gsl_matrix_view v0 = gsl_matrix_view_array(big[0], 2 * n0, 2 * n0), v1 = gsl_matrix_view_array(big[1], 2 * n1, 2 * n1);
      gsl_matrix_set_zero(&v0.matrix);
      gsl_matrix_set_zero(&v1.matrix);
      gsl_matrix *Am[2] = {&v0.matrix, &v1.matrix};
      pair_rotation_build(ws, d[2] / s, d[0] / s);
      ws->check_leak = 1;
      ws->leak = 0.0;
      pair_axial_block(ws, ix, s, 0.0, ws->axial_K);
      pair_axial_add(ws, ix, ws->axial_K, 1, Am, 0, 1);
      ws->check_leak = 0;
      double worst = 0.0, scale = 0.0;
      for (int sec = 0; sec < 2; sec++) {
        const size_t ns = (size_t)ix->ns[sec];
        for (size_t r = 0; r < ns; r++)
          for (size_t k = 0; k < ns; k++) {
            const double a = Am[sec]->data[(ns + r) * Am[sec]->tda + k], b = lab[sec][r * ns + k];
            worst = fmax(worst, fabs(a - b));
            scale = fmax(scale, fabs(b));
          }
      }
      /* entries up to O(1) summed from ~6 L^2 terms per projection: rounding 1e-13 of the largest */
      EWDLS_CHECK(worst <= 1e-13 * scale, "config %d: rotated axial block vs laboratory frame: %.3g (largest %.3g)", c,
                  worst, scale);
      EWDLS_CHECK(leak <= 1e-13 * scale && ws->leak <= 1e-13 * scale, "config %d: no cross-sector coupling (%.3g, %.3g)",
                  c, leak, ws->leak);
    }
    /* the wall image of a sphere on itself, evaluated on one meridian (axisymmetric about the
     * vertical) against every node in the laboratory frame: heights from near contact on */
    const double zs[3] = {1.05, 1.5, 4.0};
    for (int c = 0; c < 3; c++) {
      const double leak = lab_block(ws, 1, zs[c], 0.0, 0.0, lab);
      ws->check_leak = 1;
      ws->leak = 0.0;
      pair_axial_block(ws, ix, 0.0, zs[c], big);
      ws->check_leak = 0;
      double worst = 0.0, scale = 0.0;
      for (int sec = 0; sec < 2; sec++) {
        const size_t ns = (size_t)ix->ns[sec];
        for (size_t k = 0; k < ns * ns; k++) {
          worst = fmax(worst, fabs(big[sec][k] - lab[sec][k]));
          scale = fmax(scale, fabs(lab[sec][k]));
        }
      }
      /* the same sums as above; the image entries reach O(10) at z = 1.05 */
      EWDLS_CHECK(worst <= 1e-13 * scale, "z = %g: meridian self-image block vs laboratory frame: %.3g (largest %.3g)",
                  zs[c], worst, scale);
      EWDLS_CHECK(leak <= 1e-13 * scale && ws->leak <= 1e-13 * scale, "z = %g: self image, no cross-sector coupling",
                  zs[c]);
    }
    for (int k = 0; k < 2; k++) {
      free(lab[k]);
      free(big[k]);
    }
    ewdls_pair_workspace_free(ws);
  }

  /* TWO_FREE_LAB (every m, rotated blocks) = TWO_FREE (m <= 1 on the line of centres):
   * friction entries O(1); the solves differ by the rounding of W (1e-14) amplified by the
   * condition of I + K (< 100 at s >= 2.2, L = 8): 1e-11. */
  {
    ewdls_pair_workspace *ws = pair_workspace_alloc_grid(8, 0);
    EWDLS_CHECK(ws != NULL, "workspace L = 8");
    if (!ws) return ewdls_test_finish();
    const double cfg[4][3] = {{1.5, 2.5, 2.0}, {1.01, 1.01, 2.2}, {3.0, 1.5, 5.0}, {2.0, 9.0, 0.0}};
    for (int c = 0; c < 4; c++) {
      double za[12][12], zb[12][12];
      EWDLS_CHECK(pair_friction_raw(ws, PAIR_GEOM_TWO_FREE_LAB, cfg[c][0], cfg[c][1], cfg[c][2], za) == 0 &&
                      pair_friction_raw(ws, PAIR_GEOM_TWO_FREE, cfg[c][0], cfg[c][1], cfg[c][2], zb) == 0,
                  "free solves");
      double worst = 0.0;
      for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) worst = fmax(worst, fabs(za[i][j] - zb[i][j]));
      EWDLS_CHECK(worst < 1e-11, "config %d: lab-frame free pair vs line of centres: %.3g", c, worst);
    }
    ewdls_pair_workspace_free(ws);
  }
  return ewdls_test_finish();
}
