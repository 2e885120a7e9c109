/* test_pair_split.c: the neighbour's part of the self-mobilities, dmu11 = mu11 - mu_s(z1) and
 * dmu22, computed directly (src/mobility/ewdls_pair.h; docs/derivations/pair.md §10), and the
 * far-pair rule of the sphere-sphere lubrication correction (pair_lub_skip_distance).
 *  - where the subtraction keeps its digits (near and mid-range pairs), dmu equals
 *    mu - mu_s formed from independent values: the exact one-sphere mobilities of
 *    ewdls_wall.h (lubrication ALL and WALL), the solver's own one-sphere friction inverted
 *    (NONE), 1 without the wall;
 *  - without the wall, far apart, dmu11 equals the exact two-sphere far field
 *    (x11a - 1) ee + (y11a - 1)(I - ee), summed from the Jeffrey-Onishi series without its
 *    leading 1 (ewdls_twosphere_series), to 1e-12 relative or 1e-14/s^2 absolute, out to
 *    s = 1000, where mu11 - 1 formed by subtraction (~1e-16 absolute) would miss by 1e4 times
 *    the tolerance;
 *  - with the wall, the sphere at z1 = 201 and its neighbour 400 .. 1500 away: orders 8
 *    and 10 agree to 1e-9 relative (a subtraction would leave ~1e-16 absolute), and the
 *    exchange of the spheres maps dmu11 onto dmu22;
 *  - at the skip distance of orders 4 .. 10 the correction zeta2^exact - zeta2^(L) is at
 *    the rounding of O(1) entries, so leaving it out beyond changes nothing but rounding.
 */
#include <math.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "ewdls_test.h"
#include "ewdls_twosphere.h"
#include "ewdls_wall.h"
#include "pair_internal.h"

static double maxabs33(const double a[3][3]) {
  double m = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) m = fmax(m, fabs(a[i][j]));
  return m;
}

/* Torque-free translational mobility of one sphere from its 6x6 friction (inverse, block UU). */
static int one_mobility(const double z6[6][6], double mu[3][3]) {
  double a[36];
  memcpy(a, z6, sizeof a);
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < i; j++) a[6 * i + j] = a[6 * j + i] = 0.5 * (a[6 * i + j] + a[6 * j + i]);
  gsl_matrix_view M = gsl_matrix_view_array(a, 6, 6);
  if (gsl_linalg_cholesky_decomp1(&M.matrix) || gsl_linalg_cholesky_invert(&M.matrix)) return 1;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) mu[i][j] = a[6 * i + j];
  return 0;
}

/* Sum_{k >= 1} c_k s^-k of a far-field series (the leading c_0 = 1 left out). */
static double series_tail(const double *c, int n, double s) {
  double v = 0.0;
  for (int k = n - 1; k >= 1; k--) v = (v + c[k]) / s;
  return v;
}

int main(void) {
  ewdls_status_init();
  ewdls_twosphere_workspace *tw = NULL;
  EWDLS_CHECK(ewdls_twosphere_alloc(0, &tw) == 0, "two-sphere tables: %s", ewdls_status_message());
  if (!tw) return ewdls_test_finish();
  ewdls_pair_workspace *w8 = NULL, *w10 = NULL;
  EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(8, tw, &w8) == 0, "workspace L = 8");
  EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(10, tw, &w10) == 0, "workspace L = 10");
  if (!w8 || !w10) return ewdls_test_finish();

  /* 1. dmu against the subtraction where it keeps its digits.  Tolerance 1e-14: both sides
   * carry the rounding of O(1) numbers (mu11 <= 1, 2^-53 = 1.1e-16 per operation, a 12 x 12
   * Cholesky inverse and the one-sphere inverse: a few tens of units). */
  {
    const double cfg[4][3] = {{1.01, 1.01, 2.01}, {1.5, 2.5, 3.0}, {1.0001, 1.2, 2.3}, {4.0, 6.0, 8.0}};
    const int lub[3] = {EWDLS_PAIR_LUB_ALL, EWDLS_PAIR_LUB_WALL, EWDLS_PAIR_LUB_NONE};
    for (int l = 0; l < 3; l++)
      for (int c = 0; c < 4; c++) {
        ewdls_pair_options o;
        ewdls_pair_options_default(&o);
        o.lubrication = lub[l];
        ewdls_pair_result r;
        EWDLS_CHECK(ewdls_pair_mobility(w8, cfg[c][0], cfg[c][1], cfg[c][2], &o, &r) == 0, "solve");
        for (int sph = 0; sph < 2; sph++) {
          const double z = cfg[c][sph];
          double mus[3][3] = {{0}};
          if (lub[l] == EWDLS_PAIR_LUB_NONE) {
            double z6[6][6];
            EWDLS_CHECK(ewdls_pair_friction_one_wall(w8, z, z6) == 0 && one_mobility((const double(*)[6])z6, mus) == 0,
                        "one-sphere multipole friction");
          } else {
            ewdls_result fpa, fpe;
            EWDLS_CHECK(ewdls_wall_fpar_gap(z - 1.0, &fpa) == 0 && ewdls_wall_fperp_gap(z - 1.0, &fpe) == 0, "f(gap)");
            mus[0][0] = mus[1][1] = fpa.val;
            mus[2][2] = fpe.val;
          }
          const double(*mu)[3] = (const double(*)[3])(sph ? r.mu22 : r.mu11);
          const double(*dmu)[3] = (const double(*)[3])(sph ? r.dmu22 : r.dmu11);
          double e = 0.0;
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) e = fmax(e, fabs(dmu[a][b] - (mu[a][b] - mus[a][b])));
          EWDLS_CHECK(e <= 1e-14, "lubrication %d, config %d, sphere %d: |dmu - (mu - mu_s)| = %.2e", lub[l], c, sph + 1,
                      e);
        }
      }
    /* no wall: mu_s = 1 */
    ewdls_pair_options o;
    ewdls_pair_options_default(&o);
    o.wall = 0;
    ewdls_pair_result r;
    EWDLS_CHECK(ewdls_pair_mobility(w8, 3.0, 5.5, 1.2, &o, &r) == 0, "solve without the wall");
    double e = 0.0;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) e = fmax(e, fabs(r.dmu11[a][b] - (r.mu11[a][b] - (a == b))));
    EWDLS_CHECK(e <= 1e-14, "no wall: |dmu11 - (mu11 - 1)| = %.2e", e);
  }

  /* 2. No wall, far apart: the exact far field.  The Jeffrey-Onishi mobility series converge
   * like (2/s)^k; 60 terms at s >= 8 leave < 1e-18 of the tail.  Tolerance: 1e-12 relative or
   * 1e-14/s^2 absolute.  Below the skip distance (12.8 at L = 8) dmu is zeta2^exact - zeta0
   * inverted, with ~1e-16 absolute (1e-12 of dmu11 = 6e-4 at s = 8).  Beyond, it is the
   * multipole solve: its rounding, 2^-53 of the largest coefficients of a column (the
   * neighbour's response, ~1/s), comes back to the sphere's own coefficients through one more
   * coupling ~1/s, so ~1e-16 c/s^2 with c the Oseen constants summed over the unknowns
   * (measured 5e-16/s^2 .. 1.2e-15/s^2 at s = 20 .. 1000); the free pair's truncation error
   * there is below 1e-18 (bench_lub_far) and falls like s^-20. */
  {
    double cx[60], cy[60];
    EWDLS_CHECK(ewdls_twosphere_series(tw, "x11a", 60, cx) == 0 && ewdls_twosphere_series(tw, "y11a", 60, cy) == 0,
                "far-field series");
    const double sv[5] = {8.0, 20.0, 50.0, 200.0, 1000.0};
    ewdls_pair_options o;
    ewdls_pair_options_default(&o);
    o.wall = 0;
    for (int i = 0; i < 5; i++) {
      const double s = sv[i], th = 0.6, ex = sin(th), ez = cos(th); /* e = (sin th, 0, cos th) */
      ewdls_pair_result r;
      EWDLS_CHECK(ewdls_pair_mobility(w8, 10.0, 10.0 + s * ez, s * ex, &o, &r) == 0, "solve at s = %g", s);
      const double dx = series_tail(cx, 60, s), dy = series_tail(cy, 60, s);
      const double e[3] = {ex, 0.0, ez};
      double want[3][3];
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) want[a][b] = dx * e[a] * e[b] + dy * ((a == b) - e[a] * e[b]);
      double err = 0.0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) err = fmax(err, fabs(r.dmu11[a][b] - want[a][b]));
      const double tol = fmax(1e-12 * maxabs33((const double(*)[3])want), 1e-14 / (s * s));
      /* the measured size, quoted in docs/derivations/pair.md §10 */
      printf("no wall, s = %6g: |dmu11 - far field| = %.2e of %.2e, s^2 x error = %.2e\n", s, err,
             maxabs33((const double(*)[3])want), s * s * err);
      EWDLS_CHECK(err <= tol, "s = %g: |dmu11 - exact far field| = %.2e of %.2e (tolerance %.2e)", s, err,
                  maxabs33((const double(*)[3])want), tol);
    }
  }

  /* 3. With the wall, far from the neighbour: two orders agree, and the exchange symmetry.
   * The true order step is ~1e-20 at these distances (tests/bench/bench_self_floor); what the
   * two solves differ by is their rounding, ~1e-16/s^2 absolute (section 2), measured here at
   * 2e-12 .. 5e-11 of dmu11 = 2e-13 .. 9e-11 (printed).  The tolerance 1e-9 relative leaves
   * a margin of 20 over that, while ~1e-16 absolute, what a subtraction of O(1) numbers
   * leaves, is 1e3 .. 4e5 times the tolerance here. */
  {
    const double z1 = 201.0, pos[4][2] = {{150.0, 380.0}, {-120.0, 900.0}, {600.0, 1300.0}, {30.0, 500.0}};
    for (int i = 0; i < 4; i++) {
      const double z2 = z1 + pos[i][0], rho = pos[i][1];
      ewdls_pair_result r8, r10, x;
      EWDLS_CHECK(ewdls_pair_mobility(w8, z1, z2, rho, NULL, &r8) == 0 && ewdls_pair_mobility(w10, z1, z2, rho, NULL, &r10) == 0,
                  "far solves");
      double d = 0.0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) d = fmax(d, fabs(r8.dmu11[a][b] - r10.dmu11[a][b]));
      const double scale = maxabs33((const double(*)[3])r10.dmu11);
      printf("wall, z1 = 201, z2 = %g, rho = %g: |dmu11| = %.2e, |dmu11(8) - dmu11(10)| / |dmu11| = %.2e\n", z2, rho,
             scale, scale > 0.0 ? d / scale : 0.0);
      EWDLS_CHECK(scale > 0.0 && d <= 1e-9 * scale, "z2 = %g, rho = %g: |dmu11(8) - dmu11(10)| = %.2e of %.2e", z2, rho, d,
                  scale);
      /* exchange: sphere 2 at the origin's height z2, sphere 1 at rho; the x -> -x mirror P
       * maps the swapped configuration onto the original, dmu11' = P dmu22 P */
      EWDLS_CHECK(ewdls_pair_mobility(w8, z2, z1, rho, NULL, &x) == 0, "exchanged solve");
      double ex = 0.0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          const double p = ((a == 0) != (b == 0)) ? -1.0 : 1.0;
          ex = fmax(ex, fabs(x.dmu11[a][b] - p * r8.dmu22[a][b]));
        }
      EWDLS_CHECK(ex <= 1e-9 * maxabs33((const double(*)[3])r8.dmu22), "exchange: %.2e", ex);
    }
  }

  /* 4. The skip distance: there the correction is rounding.  Tolerance 2e-15: the difference
   * of two O(1) frictions (entries up to 4/3 and sums of a few terms) is a few units of
   * 2^-53 (bench_lub_far measured 4.4e-16 .. 1.1e-15 where the correction is below rounding). */
  for (int L = 4; L <= 10; L += 2) {
    ewdls_pair_workspace *w = NULL;
    EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(L, tw, &w) == 0, "workspace L = %d", L);
    if (!w) break;
    const double s = pair_lub_skip_distance(L), th = 0.6;
    const double r[3] = {s * sin(th), 0.0, s * cos(th)};
    double ml[12][12], R[144];
    EWDLS_CHECK(pair_friction_raw(w, PAIR_GEOM_TWO_FREE, 2.0, 2.0 + r[2], r[0], ml) == 0 &&
                    ewdls_twosphere_matrices(tw, r, R, NULL) == 0,
                "free pair at s = %g", s);
    static const int blk[4] = {0, 2, 1, 3}; /* theirs (U1, U2, Om1, Om2), ours (U1, Om1, U2, Om2) */
    double mx = 0.0;
    for (int bi = 0; bi < 4; bi++)
      for (int bj = 0; bj < 4; bj++)
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++)
            mx = fmax(mx, fabs(R[(3 * blk[bi] + a) * 12 + 3 * blk[bj] + b] - ml[3 * bi + a][3 * bj + b]));
    EWDLS_CHECK(mx <= 2e-15, "L = %d, s = %.2f: |zeta2^exact - zeta2^(L)| = %.2e", L, s, mx);
    if (L > 4) EWDLS_CHECK(s < pair_lub_skip_distance(L - 2), "skip distance falls with the order");
    ewdls_pair_workspace_free(w);
  }
  ewdls_pair_workspace_free(w8);
  ewdls_pair_workspace_free(w10);
  ewdls_twosphere_free(tw);
  return ewdls_test_finish();
}
