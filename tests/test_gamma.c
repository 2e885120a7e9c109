/* test_gamma.c: Gamma1, Gamma2 and their parts from the tables (src/gamma).
 *
 * Fixture: until the generator writes /h2, a database is written here through the db
 * layer: the groups /g1, /g2, /self, /single_sphere, /structure copied from the shipped
 * tables/ewdls.h5, plus an /h2 group on a small grid with H_par = H_perp = S2_dist
 * (computed with ewdls_structure_s2_dist) and H_I = H_R = 0: the exact mu12 -> identity
 * limit of H2_dist (ewdls_dist.h, docs/derivations/distinct-part.md).  A second variant
 * ("synthetic") adds smooth off-diagonal parts H_I = 0.5 S2_dist (even in Q_perp) and
 * H_R = 0.3 Q_perp/(1 + Q_perp^2) S2_dist (odd): not physics, but it exercises the
 * H_I/H_R terms, their sign and the odd mirroring.  A third is a single kd slice.
 *
 * References are independent of the module:
 *   - S2_dist (and H_par, H_perp) at random off-grid points vs ewdls_structure_s2_dist,
 *     within the reported error, and the estimate no more than a bounded factor above
 *     the actual error (it must mean something);
 *   - Gamma1 vs ewdls_experiment_gamma1 with G1 from ewdls_average_g1;
 *   - Gamma2 vs the closed form with directly computed S2_dist and G2 from ewdls_g2_eval
 *     (the quadrature path over /self, not the /g2 table the module interpolates), and,
 *     for the synthetic fixture, vs ewdls_experiment_gamma_components (the bilinear form
 *     with its own H_I sign) applied to H2 = H2_self + H2_dist: Gamma2 = [B(H2) - Gamma1 S2]/S1;
 *   - symmetry: H_R odd, everything else even in Q_perp;
 *   - isosbestic point of S vs a root of the direct S2_dist found by bisection;
 *   - refusals outside the grid (EWDLS_ERANGE, message with quantity, axis and range),
 *     phi outside [0, 0.5), missing /h2, a table loaded without the part asked for.
 *
 * `test_gamma --write-fixture PATH [--slice KD] [--synthetic] [--full]` only writes a fixture
 * (used by tests/cli/gamma.sh and friends).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "ewdls_average.h"
#include "ewdls_db.h"
#include "ewdls_schema.h"
#include "ewdls_experiment.h"
#include "ewdls_g2.h"
#include "ewdls_gamma.h"
#include "ewdls_interp.h"
#include "ewdls_structure.h"
#include "ewdls_test.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char SHIPPED[] = EWDLS_SOURCE_DIR "/tables/ewdls.h5";

/* Fixture /h2 grid: kd 10 per decade over 0.5 .. 5 (the generator's density, 21 over
 * 0.1 .. 10), Q_perp d 0 .. 8 step 0.2 and Q_par d 0.2 .. 12 step 0.1 (the generator's
 * steps, docs/database.md), smaller ranges to keep the fixture cheap (~0.3 s).
 * --full: the generator's grid itself (21 x 51 x 199, ~1.5 s), for timings and docs. */
typedef struct {
  size_t nkd, nqp, nq;
  double kd0, qpmax, qmax; /* kd from kd0 in steps of 10^0.1; qperp 0 .. qpmax; qpar 0.2 .. qmax */
} fixture_grid;
static const fixture_grid SMALL = {11, 41, 119, 0.5, 8.0, 12.0}, FULL = {21, 51, 199, 0.1, 10.0, 20.0};

static double urand(uint64_t *s) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

/* ---------------------------------------------------------------- fixture */

static const char *const COPIED[] = {"/g1/", "/g2/", "/self/", "/single_sphere/", "/structure/"};

static int copied(const char *p) {
  for (size_t i = 0; i < sizeof COPIED / sizeof *COPIED; i++)
    if (strncmp(p, COPIED[i], strlen(COPIED[i])) == 0) return 1;
  return 0;
}

/* Copy the data sets of the COPIED groups, axes first (data sets refer to them). */
static int copy_groups(const ewdls_db *src, ewdls_db_writer *w) {
  char **paths = NULL;
  size_t n = 0;
  int s = ewdls_db_list(src, &paths, &n);
  for (int pass = 0; pass < 2 && !s; pass++)
    for (size_t i = 0; i < n && !s; i++) {
      char *kind = NULL, *units = NULL, *desc = NULL, **axes = NULL;
      double *v = NULL, *e = NULL;
      size_t dims[EWDLS_DB_MAX_RANK], na = 0;
      int rank;
      if (!copied(paths[i]) || ewdls_db_get_attr_string(src, paths[i], "kind", &kind)) continue;
      const int axis = strcmp(kind, "axis") == 0;
      if ((axis && pass == 0) || (strcmp(kind, "data") == 0 && pass == 1)) {
        s = ewdls_db_get_attr_string(src, paths[i], "units", &units);
        if (!s) s = ewdls_db_get_attr_string(src, paths[i], "description", &desc);
        if (!s) s = ewdls_db_read(src, paths[i], &v, dims, &rank);
        if (!s && axis) s = ewdls_db_writer_put_axis(w, paths[i], dims[0], v, units, desc);
        if (!s && !axis) {
          char ep[256];
          snprintf(ep, sizeof ep, "%s_err", paths[i]);
          if (ewdls_db_has(src, ep)) s = ewdls_db_read_err(src, paths[i], &e, dims, &rank);
          if (!s) s = ewdls_db_axes(src, paths[i], &axes, &na);
          if (!s) s = ewdls_db_writer_put(w, paths[i], rank, dims, (const char *const *)axes, v, e, units, desc);
        }
      }
      free(kind), free(units), free(desc), free(v), free(e);
      ewdls_db_strings_free(axes, na);
    }
  ewdls_db_strings_free(paths, n);
  return s;
}

static double synthetic_hr_factor(double qperp) { return 0.3 * qperp / (1.0 + qperp * qperp); }

/* Write a fixture database: slice > 0 gives a single kd node there. */
static int write_fixture(const char *path, double slice, int synthetic, const fixture_grid *gr) {
  const size_t nk = slice > 0 ? 1 : gr->nkd, nqp = gr->nqp, nq = gr->nq;
  double *kd = malloc(nk * sizeof *kd), *qp = malloc(nqp * sizeof *qp), *q = malloc(nq * sizeof *q);
  for (size_t i = 0; i < nk; i++) kd[i] = slice > 0 ? slice : gr->kd0 * pow(10.0, 0.1 * (double)i);
  for (size_t i = 0; i < nqp; i++) qp[i] = gr->qpmax * (double)i / (double)(nqp - 1);
  for (size_t i = 0; i < nq; i++) q[i] = 0.2 + (gr->qmax - 0.2) * (double)i / (double)(nq - 1);
  const size_t N = nk * nqp * nq;
  double *v[5], *e[5];
  for (int c = 0; c < 5; c++) v[c] = calloc(N, sizeof(double)), e[c] = calloc(N, sizeof(double));
  ewdls_db *src = NULL;
  ewdls_db_writer *w = NULL;
  ewdls_structure_workspace *ws = NULL;
  EWDLS_CHECK(ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &ws) == EWDLS_SUCCESS,
              "structure workspace: %s", ewdls_status_message());
  int s = ewdls_db_open(SHIPPED, &src);
  for (size_t a = 0; a < nk && !s; a++)
    for (size_t b = 0; b < nqp && !s; b++)
      for (size_t c = 0; c < nq && !s; c++) {
        const size_t i = (a * nqp + b) * nq + c;
        ewdls_result r;
        s = ewdls_structure_s2_dist(kd[a], q[c], qp[b], ws, &r);
        v[0][i] = v[1][i] = v[4][i] = r.val; /* H_par, H_perp, S2_dist */
        e[0][i] = e[1][i] = e[4][i] = r.err;
        if (synthetic) {
          v[2][i] = 0.5 * r.val, e[2][i] = 0.5 * r.err;
          const double f = synthetic_hr_factor(qp[b]);
          v[3][i] = f * r.val, e[3][i] = fabs(f) * r.err;
        }
      }
  if (!s) s = ewdls_db_writer_alloc(path, &w);
  if (!s) s = ewdls_db_writer_set_provenance(w, "test_gamma", "0", "none", "{\"fixture\": \"mu12 -> identity\"}");
  if (!s) s = copy_groups(src, w);
  static const char *const name[5] = {"/h2/H_par", "/h2/H_perp", "/h2/H_I", "/h2/H_R", "/h2/S2_dist"};
  const char *axes[3] = {"/h2/kd", "/h2/qperp", "/h2/qpar"};
  const size_t dims[3] = {nk, nqp, nq};
  if (!s) s = ewdls_db_writer_put_axis(w, axes[0], nk, kd, "1", "kappa d");
  if (!s) s = ewdls_db_writer_put_axis(w, axes[1], nqp, qp, "1", "Q_perp d");
  if (!s) s = ewdls_db_writer_put_axis(w, axes[2], nq, q, "1", "Q_par d");
  for (int c = 0; c < 5 && !s; c++)
    s = ewdls_db_writer_put(w, name[c], 3, dims, axes, v[c], e[c], c < 4 ? "mu0" : "1",
                            synthetic ? "test fixture: identity limit + synthetic off-diagonal parts"
                                      : "test fixture: mu12 -> identity limit (H = S2_dist)");
  if (!s) s = ewdls_db_writer_commit(w);
  ewdls_db_writer_free(w);
  ewdls_db_close(src);
  ewdls_structure_workspace_free(ws);
  for (int c = 0; c < 5; c++) free(v[c]), free(e[c]);
  free(kd), free(qp), free(q);
  return s;
}

/* ---------------------------------------------------------------- tests */

static ewdls_structure_workspace *ws;

static double s2d(double kd, double qpar, double qperp, double *err) {
  ewdls_result r;
  int s = ewdls_structure_s2_dist(kd, qpar, qperp, ws, &r);
  EWDLS_CHECK(s == 0, "s2_dist: %s", ewdls_status_message());
  if (err) *err = r.err;
  return r.val;
}

/* Interpolated S2_dist, H_par, H_perp against the direct quadrature at random points. */
static void test_dist_accuracy(ewdls_gamma_table *t) {
  uint64_t seed = 0x2545f4914f6cdd1dull;
  const int npts = 300;
  int covered = 0;
  double worst_ratio = 0, max_err = 0, max_est = 0, sum_log = 0;
  for (int i = 0; i < npts; i++) {
    const double kd = 0.5 * pow(10.0, urand(&seed)), qperp = 8 * urand(&seed), qpar = 0.2 + 11.8 * urand(&seed);
    ewdls_gamma_dist d;
    int s = ewdls_gamma_eval_dist(t, kd, qpar, qperp, &d);
    EWDLS_CHECK(s == 0, "eval_dist: %s", ewdls_status_message());
    const double ref = s2d(kd, qpar, qperp, NULL), err = fabs(d.s2_dist.val - ref);
    if (err <= d.s2_dist.err) covered++;
    else if (getenv("GAMMA_VERBOSE")) printf("miss kd %.4f qperp %.4f qpar %.4f: err %.2e est %.2e\n", kd, qperp, qpar, err, d.s2_dist.err);
    EWDLS_CHECK(d.h_par.val == d.s2_dist.val && d.h_perp.val == d.s2_dist.val, "H_par = H_perp = S2_dist in the fixture");
    worst_ratio = fmax(worst_ratio, err / d.s2_dist.err);
    max_err = fmax(max_err, err), max_est = fmax(max_est, d.s2_dist.err);
    sum_log += log10(d.s2_dist.err / fmax(err, 1e-300));
  }
  printf("S2_dist at %d random points: %d covered, worst actual/estimate %.2f, max actual %.2e, max estimate %.2e,"
         " geometric-mean estimate/actual %.1f\n",
         npts, covered, worst_ratio, max_err, max_est, pow(10.0, sum_log / npts));
  /* The interpolation error estimate is an estimate, not a bound (docs/interpolation.md §3:
   * 995/1000 covered, worst 1.84x, for S2_dist/S1 on the v1 grid).  Measured here: 296/300,
   * worst 1.27x (docs/derivations/gamma.md §5).  Ask for 95 % and no point worse than 4x. */
  EWDLS_CHECK(covered >= 0.95 * npts, "S2_dist: only %d of %d points within the error estimate", covered, npts);
  EWDLS_CHECK(worst_ratio < 4.0, "S2_dist: actual error %.2f x the estimate", worst_ratio);
  /* Meaningful: the largest estimate is within a factor 20 of the largest actual error
   * (an estimate of 2|s - p5| is expected to be ~2-10x the error where resolved). */
  EWDLS_CHECK(max_est < 20 * max_err, "S2_dist: estimate %.2e vs actual %.2e is not meaningful", max_est, max_err);
}

/* The kd slice (collapsed along kd with the local stencil, docs/derivations/kd-stencil.md,
 * then a 2-D plan) against the tensor-product spline, a 3-D plan of S2_dist/S1 built here
 * from the fixture's data: at the kd nodes both are the 2-D spline of the stored slice,
 * so they agree to rounding; between them both interpolate the same data, so they agree
 * within the sum of their reported errors. */
static void test_slice_exact(ewdls_gamma_table *t, const ewdls_db *db) {
  double *v = NULL, *ax[3] = {0};
  size_t d[EWDLS_DB_MAX_RANK], da[EWDLS_DB_MAX_RANK];
  int r, s = ewdls_db_read(db, "/h2/S2_dist", &v, d, &r);
  const char *const names[3] = {"/h2/kd", "/h2/qperp", "/h2/qpar"};
  for (int k = 0; k < 3 && !s; k++) s = ewdls_db_read(db, names[k], &ax[k], da, &r);
  EWDLS_CHECK(s == 0, "read fixture");
  if (s) return;
  for (size_t a = 0; a < d[0]; a++)
    for (size_t l = 0; l < d[1] * d[2]; l++) v[a * d[1] * d[2] + l] *= exp(0.5 * ax[0][a]);
  const ewdls_interp_axis ia[3] = {
      {"kd", d[0], ax[0], EWDLS_INTERP_LOG}, {"qperp", d[1], ax[1], EWDLS_INTERP_EVEN}, {"qpar", d[2], ax[2], 0}};
  ewdls_interp_plan *p = NULL;
  s = ewdls_interp_plan_alloc("S2_dist", 3, ia, v, NULL, &p);
  EWDLS_CHECK(s == 0, "3-D plan: %s", ewdls_status_message());
  uint64_t seed = 77;
  double worst = 0, worst_off = 0;
  for (int i = 0; i < 100 && !s; i++) {
    const int on = i % 2 == 0; /* every other point on a kd node */
    const double x[3] = {on ? ax[0][(size_t)(urand(&seed) * (double)d[0])] : 0.5 * pow(10.0, urand(&seed)),
                         16 * urand(&seed) - 8, 0.2 + 11.8 * urand(&seed)};
    ewdls_interp_value full;
    ewdls_gamma_dist o;
    ewdls_result s1;
    s = ewdls_interp_eval(p, x, &full);
    s |= ewdls_gamma_eval_dist(t, x[0], x[2], x[1], &o);
    s |= ewdls_structure_s1(x[0], &s1);
    const double sl = o.s2_dist.val / s1.val, dev = fabs(sl - full.val);
    if (on) worst = fmax(worst, dev / fmax(fabs(full.val), 1e-3));
    else worst_off = fmax(worst_off, dev / (o.s2_dist.err / s1.val + full.err_interp));
  }
  /* on the nodes: rounding of two different summation orders over ~4^3 terms of size
   * ~|S2_dist/S1| and of the division by S1 (a few ulp) */
  EWDLS_CHECK(s == 0 && worst < 1e-12, "slice vs 3-D spline at the kd nodes: %.3g", worst);
  EWDLS_CHECK(worst_off < 1.0, "slice vs 3-D spline between the kd nodes: %.3g x the two reported errors", worst_off);
  ewdls_interp_plan_free(p);
  free(v);
  for (int k = 0; k < 3; k++) free(ax[k]);
}

static void g_direct(double kd, ewdls_g2_table *g2t, ewdls_average_workspace *aw, ewdls_result g1[2], ewdls_result g2[2]) {
  int s = ewdls_average_g1(kd, aw, &g1[1], &g1[0]);
  EWDLS_CHECK(s == 0, "g1: %s", ewdls_status_message());
  s = ewdls_g2_eval(g2t, kd, aw, &g2[1], &g2[0]);
  EWDLS_CHECK(s == 0, "g2: %s", ewdls_status_message());
}

static ewdls_g2_table *load_self_table(const ewdls_db *db) {
  ewdls_g2_table *t = NULL;
  return ewdls_schema_load_self(db, &t) ? NULL : t;
}

/* Gamma1, Gamma2 against independent combinations. synthetic: the fixture has H_I, H_R. */
static void test_gamma_values(ewdls_gamma_table *t, const ewdls_db *db, int synthetic) {
  ewdls_g2_table *g2t = load_self_table(db);
  ewdls_average_workspace *aw = NULL;
  EWDLS_CHECK(ewdls_average_workspace_alloc(&aw) == EWDLS_SUCCESS, "average workspace: %s", ewdls_status_message());
  const double pts[][3] = {{0.7, 3.3, 1.1}, {1.3, 0.45, 0.0}, {2.6, 6.05, 2.9}, {4.1, 9.5, 7.3}, {2.6, 1.0, -2.9}};
  for (size_t i = 0; i < sizeof pts / sizeof *pts; i++) {
    const double kd = pts[i][0], qpar = pts[i][1], qperp = pts[i][2], phi = 0.2;
    ewdls_gamma_parts o;
    int s = ewdls_gamma_eval(t, kd, qpar, qperp, phi, &o);
    EWDLS_CHECK(s == 0, "eval: %s", ewdls_status_message());
    ewdls_result g1[2], g2[2], ref1;
    g_direct(kd, g2t, aw, g1, g2);
    s = ewdls_experiment_gamma1(kd, qpar, qperp, g1[0], g1[1], &ref1);
    EWDLS_CHECK(s == 0, "experiment_gamma1");
    /* G1 is interpolated from /g1 (error ~1e-10, src/gamma): Gamma1 against the direct G1
     * within the two error estimates, and the combination itself exactly against
     * ewdls_experiment_gamma1 fed with the table's own G1 values. */
    EWDLS_CHECK_ABS(o.gamma1.val, ref1.val, o.gamma1.err + ref1.err, "Gamma1 vs ewdls_experiment_gamma1 (direct G1)");
    ewdls_result same;
    s = ewdls_experiment_gamma1(kd, qpar, qperp, o.self.g1_par, o.self.g1_perp, &same);
    EWDLS_CHECK(s == 0, "experiment_gamma1 (table G1)");
    EWDLS_CHECK_REL(o.gamma1.val, same.val, 1e-13, "Gamma1 vs ewdls_experiment_gamma1 (same G1)");
    EWDLS_CHECK(o.gamma1.err >= 0.5 * same.err && o.gamma1.err <= 2 * same.err, "Gamma1 err %g vs %g", o.gamma1.err,
                same.err);
    /* G2 from /g2 (interpolated) vs the quadrature over /self, within the reported error. */
    EWDLS_CHECK(fabs(o.self.g2_par.val - g2[0].val) <= o.self.g2_par.err, "G2_par %g vs %g (err %g)", o.self.g2_par.val,
                g2[0].val, o.self.g2_par.err);
    EWDLS_CHECK(fabs(o.self.g2_perp.val - g2[1].val) <= o.self.g2_perp.err, "G2_perp");
    const double s1 = exp(-0.5 * kd), sd = s2d(kd, qpar, qperp, NULL);
    const double wpar = qpar * qpar, wperp = kd * kd / 4 + qperp * qperp;
    double ref2;
    if (!synthetic) {
      /* mu12 -> identity: H2dist_c = S2_dist, so the bracket is G2_c + (1 - G1_c) S2_dist/S1. */
      ref2 = wpar * (g2[0].val + (1 - g1[0].val) * sd / s1) + wperp * (g2[1].val + (1 - g1[1].val) * sd / s1);
    } else {
      /* Gamma2 = [B(H2) - Gamma1 S2]/S1 with the bilinear form B of the experiment module
       * (S_w = 1), H2 = H2_self + H2_dist, H2_self = S1 G2 + G1 S2_self. */
      ewdls_result self;
      ewdls_structure_s2_self(kd, &self);
      ewdls_experiment_h h = {s1 * g2[0].val + g1[0].val * self.val + sd, s1 * g2[1].val + g1[1].val * self.val + sd,
                              0.5 * sd, synthetic_hr_factor(qperp) * sd};
      double b;
      s = ewdls_experiment_gamma_components(kd, qpar, qperp, &h, 1.0, &b);
      EWDLS_CHECK(s == 0, "gamma_components");
      ref2 = (b - ref1.val * (self.val + sd)) / s1;
    }
    EWDLS_CHECK(fabs(o.gamma2.val - ref2) <= o.gamma2.err, "Gamma2 at (%g, %g, %g): %.12g vs %.12g, err %.3g", kd,
                qpar, qperp, o.gamma2.val, ref2, o.gamma2.err);
    EWDLS_CHECK_REL(o.gamma.val, o.gamma1.val + phi * o.gamma2.val, 1e-14, "Gamma = Gamma1 + phi Gamma2");
    EWDLS_CHECK_REL(o.sw.val, s1 + phi * (o.self.s2_self.val + o.dist.s2_dist.val), 1e-14, "Sw");
    EWDLS_CHECK_REL(o.self.h2self_par.val, s1 * o.self.g2_par.val + o.self.g1_par.val * o.self.s2_self.val, 1e-14,
                    "H2_self");
    printf("Gamma at kd %.2f qpar %.2f qperp %.2f: Gamma1 %.10f +- %.1e, Gamma2 %.8f +- %.1e (ref %.8f)\n", kd, qpar,
           qperp, o.gamma1.val, o.gamma1.err, o.gamma2.val, o.gamma2.err, ref2);
  }
  ewdls_average_workspace_free(aw);
  ewdls_g2_table_free(g2t);
}

static void test_symmetry(ewdls_gamma_table *t, int synthetic) {
  const double pts[][3] = {{0.9, 2.35, 1.3}, {3.3, 7.77, 0.1}, {1.7, 0.3, 7.9}};
  for (size_t i = 0; i < 3; i++) {
    ewdls_gamma_dist a, b;
    int s = ewdls_gamma_eval_dist(t, pts[i][0], pts[i][1], pts[i][2], &a);
    s |= ewdls_gamma_eval_dist(t, pts[i][0], pts[i][1], -pts[i][2], &b);
    EWDLS_CHECK(s == 0, "symmetry eval: %s", ewdls_status_message());
    const double tol = 1e-14;
    EWDLS_CHECK_ABS(b.h_par.val, a.h_par.val, tol * fabs(a.h_par.val) + 1e-300, "H_par even");
    EWDLS_CHECK_ABS(b.h_perp.val, a.h_perp.val, tol * fabs(a.h_perp.val) + 1e-300, "H_perp even");
    EWDLS_CHECK_ABS(b.s2_dist.val, a.s2_dist.val, tol * fabs(a.s2_dist.val) + 1e-300, "S2_dist even");
    EWDLS_CHECK_ABS(b.h_i.val, a.h_i.val, tol * fabs(a.h_i.val) + 1e-300, "H_I even");
    EWDLS_CHECK_ABS(b.h_r.val, -a.h_r.val, tol * fabs(a.h_r.val) + 1e-300, "H_R odd");
    if (synthetic) {
      EWDLS_CHECK(a.h_r.val != 0, "synthetic H_R nonzero");
      const double ref = synthetic_hr_factor(pts[i][2]) * s2d(pts[i][0], pts[i][1], pts[i][2], NULL);
      /* the odd mirror: the interpolated H_R follows the synthetic function within twice its
       * estimate (an estimate, see test_dist_accuracy; measured 1.3x in the last Q_perp cell) */
      EWDLS_CHECK(fabs(a.h_r.val - ref) <= 2 * a.h_r.err, "H_R %g vs %g (err %g)", a.h_r.val, ref, a.h_r.err);
    }
  }
}

static void test_refusals(ewdls_gamma_table *t) {
  ewdls_gamma_parts o;
  ewdls_gamma_dist d;
  int s = ewdls_gamma_eval_dist(t, 2.0, 25.0, 1.0, &d);
  EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "qpar") && strstr(ewdls_status_message(), "12"),
              "qpar outside: %d %s", s, ewdls_status_message());
  s = ewdls_gamma_eval_dist(t, 0.1, 2.0, 1.0, &d);
  EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "kd") && strstr(ewdls_status_message(), "0.5"),
              "kd outside: %d %s", s, ewdls_status_message());
  s = ewdls_gamma_eval_dist(t, 2.0, 2.0, -8.5, &d);
  EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "qperp"), "qperp outside: %s", ewdls_status_message());
  s = ewdls_gamma_eval(t, 2.0, 2.0, 1.0, 0.5, &o);
  EWDLS_CHECK(s == EWDLS_EDOM && strstr(ewdls_status_message(), "phi"), "phi 0.5: %s", ewdls_status_message());
  s = ewdls_gamma_eval(t, 2.0, 2.0, 1.0, -0.01, &o);
  EWDLS_CHECK(s == EWDLS_EDOM, "phi < 0");
  s = ewdls_gamma_eval(t, 2.0, NAN, 1.0, 0.1, &o);
  EWDLS_CHECK(s == EWDLS_EINVAL, "NaN qpar");
  s = ewdls_gamma_eval(t, 2.0, 2.0, 1.0, 0.1, &o);
  EWDLS_CHECK(s == 0, "inside: %s", ewdls_status_message());
}

/* Root of the direct S2_dist along Q_par by bisection (independent of the module). */
static double direct_root(double kd, double qperp, double a, double b) {
  double fa = s2d(kd, a, qperp, NULL);
  for (int i = 0; i < 60; i++) {
    const double m = 0.5 * (a + b), fm = s2d(kd, m, qperp, NULL);
    if ((fm > 0) == (fa > 0)) a = m, fa = fm;
    else b = m;
  }
  return 0.5 * (a + b);
}

static void test_isosbestic(ewdls_gamma_table *t, int synthetic) {
  const double cases[][2] = {{2.0, 0.0}, {0.8, 2.0}, {3.7, 1.4}};
  for (size_t i = 0; i < 3; i++) {
    const double kd = cases[i][0], qperp = cases[i][1];
    ewdls_gamma_crossing c, h;
    int s = ewdls_gamma_isosbestic(t, kd, EWDLS_GAMMA_SCAN_QPAR, qperp, EWDLS_GAMMA_Q_S, &c);
    s |= ewdls_gamma_isosbestic(t, kd, EWDLS_GAMMA_SCAN_QPAR, qperp, EWDLS_GAMMA_Q_H_PAR, &h);
    EWDLS_CHECK(s == 0 && c.found && h.found, "isosbestic found: %s", ewdls_status_message());
    if (!c.found) continue;
    EWDLS_CHECK(c.x.val == h.x.val, "H_par = S2_dist: same crossing");
    /* Bracket of the direct function around the found root: +-0.05 (half a grid step). */
    const double ref = direct_root(kd, qperp, c.x.val - 0.05, c.x.val + 0.05);
    EWDLS_CHECK(fabs(c.x.val - ref) <= c.x.err, "isosbestic kd %g qperp %g: %.10f vs direct %.10f (err %.2e)", kd,
                qperp, c.x.val, ref, c.x.err);
    EWDLS_CHECK(c.peak < c.x.val && s2d(kd, c.peak, qperp, NULL) > 0, "right of a positive peak");
    EWDLS_CHECK(c.x.err < 1e-2, "error estimate %.2e is useful", c.x.err);
    printf("isosbestic S at kd %.2f qperp %.2f: qpar %.8f +- %.1e (direct %.8f), peak %.3f\n", kd, qperp, c.x.val,
           c.x.err, ref, c.peak);
    ewdls_gamma_crossing z;
    s = ewdls_gamma_isosbestic(t, kd, EWDLS_GAMMA_SCAN_QPAR, qperp, EWDLS_GAMMA_Q_H_I, &z);
    EWDLS_CHECK(s == 0 && (synthetic ? z.found : !z.found && z.note), "H_I crossing (synthetic %d)", synthetic);
  }
  /* Q_perp scan at fixed Q_par = 6 (right of the Q_par peak, so the structure peak is at
   * Q_perp = 0): the crossing is where the direct S2_dist vanishes (Newton offset). */
  ewdls_gamma_crossing c;
  const double qp = 6.0;
  int s = ewdls_gamma_isosbestic(t, 2.0, EWDLS_GAMMA_SCAN_QPERP, qp, EWDLS_GAMMA_Q_S, &c);
  EWDLS_CHECK(s == 0 && c.found && c.peak == 0.0, "Q_perp scan: %s", s ? ewdls_status_message() : c.note ? c.note : "");
  if (c.found) {
    const double v = s2d(2.0, qp, c.x.val, NULL);
    const double dv = (s2d(2.0, qp, c.x.val + 1e-4, NULL) - s2d(2.0, qp, c.x.val - 1e-4, NULL)) / 2e-4;
    EWDLS_CHECK(fabs(v / dv) <= c.x.err, "Q_perp crossing: direct S2_dist %g there (offset %g, err %g)", v, v / dv,
                c.x.err);
    printf("isosbestic S at kd 2, qpar 6 (Q_perp scan): qperp %.8f +- %.1e (direct offset %.1e)\n", c.x.val, c.x.err,
           v / dv);
  }
  /* At Q_par = 1 the distinct part stays negative for all Q_perp (checked up to Q_perp d =
   * 20 with the direct quadrature): no structure peak, reported with a note. */
  s = ewdls_gamma_isosbestic(t, 2.0, EWDLS_GAMMA_SCAN_QPERP, 1.0, EWDLS_GAMMA_Q_S, &c);
  EWDLS_CHECK(s == 0 && !c.found && c.note, "no crossing at qpar 1");
  s = ewdls_gamma_isosbestic(t, 9.0, EWDLS_GAMMA_SCAN_QPAR, 1.0, EWDLS_GAMMA_Q_S, &c);
  EWDLS_CHECK(s == EWDLS_ERANGE, "isosbestic outside the grid refused");
}

static void test_loading(const char *fixture, const char *slice) {
  ewdls_db *db = NULL;
  ewdls_gamma_table *t = NULL;
  /* The shipped database has no /h2 (yet): DIST is refused, SELF alone works. */
  int s = ewdls_db_open(SHIPPED, &db);
  EWDLS_CHECK(s == 0, "open shipped");
  if (!ewdls_db_has(db, "/h2/H_par")) {
    s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &t);
    EWDLS_CHECK(s == EWDLS_EFORMAT && t == NULL && strstr(ewdls_status_message(), "/h2"), "no /h2: %s",
                ewdls_status_message());
  }
  s = ewdls_gamma_table_load(db, EWDLS_GAMMA_SELF, &t);
  EWDLS_CHECK(s == 0, "self only: %s", ewdls_status_message());
  ewdls_gamma_self g;
  s = ewdls_gamma_eval_self(t, 2.0, &g);
  EWDLS_CHECK(s == 0 && fabs(g.g1_perp.val - 0.383) < 1e-3 && fabs(g.g1_par.val - 0.654) < 1e-3,
              "G1 at kd 2 vs Table 1 (0.383, 0.654): %g %g", g.g1_perp.val, g.g1_par.val);
  ewdls_gamma_dist d;
  s = ewdls_gamma_eval_dist(t, 2.0, 1.0, 1.0, &d);
  EWDLS_CHECK(s == EWDLS_EINVAL && strstr(ewdls_status_message(), "/h2"), "dist without DIST: %s",
              ewdls_status_message());
  ewdls_gamma_table_free(t);
  EWDLS_CHECK(ewdls_gamma_table_load(db, 0, &t) == EWDLS_EINVAL && ewdls_gamma_table_load(db, 8, &t) == EWDLS_EINVAL &&
                  ewdls_gamma_table_load(db, EWDLS_GAMMA_VALUES_ONLY, &t) == EWDLS_EINVAL,
              "bad flags");
  ewdls_db_close(db);

  /* A single kd slice: works on the node, refuses off it. */
  s = ewdls_db_open(slice, &db);
  if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &t);
  EWDLS_CHECK(s == 0, "slice: %s", ewdls_status_message());
  if (!s) {
    ewdls_gamma_parts o;
    s = ewdls_gamma_eval(t, 2.0, 3.05, 1.1, 0.1, &o);
    double e;
    const double ref = s2d(2.0, 3.05, 1.1, &e);
    EWDLS_CHECK(s == 0 && fabs(o.dist.s2_dist.val - ref) <= o.dist.s2_dist.err, "slice on the node: %g vs %g (%s)",
                o.dist.s2_dist.val, ref, ewdls_status_message());
    s = ewdls_gamma_eval(t, 2.1, 3.05, 1.1, 0.1, &o);
    EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "kd"), "slice off the node: %s",
                ewdls_status_message());
    size_t n;
    double lo, hi;
    EWDLS_CHECK(ewdls_gamma_axis(t, 0, &lo, &hi, &n) == 0 && n == 1 && lo == 2.0, "slice axis");
    EWDLS_CHECK(ewdls_gamma_axis(t, 1, &lo, &hi, &n) == 0 && lo == -8.0 && fabs(hi - 8.0) < 1e-12, "qperp axis symmetric");
    ewdls_gamma_crossing c;
    EWDLS_CHECK(ewdls_gamma_isosbestic(t, 2.0, EWDLS_GAMMA_SCAN_QPAR, 0.0, EWDLS_GAMMA_Q_S, &c) == 0 && c.found,
                "slice isosbestic");
    ewdls_gamma_table_free(t);
    t = NULL;
  }
  ewdls_db_close(db);
  (void)fixture;
}

/* EWDLS_GAMMA_VALUES_ONLY (no /h2 error data sets read): bitwise the same values, and
 * errors no larger (the stored part is left out, the interpolation estimate stays). */
static void test_values_only(ewdls_gamma_table *full, const ewdls_db *db) {
  ewdls_gamma_table *v = NULL;
  int s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL | EWDLS_GAMMA_VALUES_ONLY, &v);
  EWDLS_CHECK(s == 0, "values-only load: %s", ewdls_status_message());
  if (s) return;
  static const double pt[4][3] = {{0.6, 1.1, 0.0}, {1.7, 4.3, 2.9}, {3.1, 6.2, 1.3}, {4.7, 8.9, 0.4}}; /* inside SMALL */
  for (int i = 0; i < 4; i++) {
    ewdls_gamma_parts a, b;
    int sa = ewdls_gamma_eval(full, pt[i][0], pt[i][1], pt[i][2], 0.1, &a);
    int sb = ewdls_gamma_eval(v, pt[i][0], pt[i][1], pt[i][2], 0.1, &b);
    EWDLS_CHECK(sa == 0 && sb == 0, "eval at point %d: %s", i, ewdls_status_message());
    EWDLS_CHECK(a.gamma.val == b.gamma.val && a.gamma2.val == b.gamma2.val, "values-only changes Gamma at point %d", i);
    EWDLS_CHECK(b.gamma2.err <= a.gamma2.err, "values-only Gamma2 error %g above the full %g", b.gamma2.err,
                a.gamma2.err);
  }
  ewdls_gamma_table_free(v);
}

/* EWDLS_GAMMA_NO_ESTIMATES (values only, no error estimate anywhere in the distinct part):
 * every value bitwise the one of the full path, at kd nodes and between them, qperp = 0
 * (where H_R is zero by oddness), negative and positive qperp, several points per kd (the
 * located point and the self part reused); the errors that depend on the distinct parts NaN,
 * the self part's the full ones.  Also with S2_dist alone (EWDLS_GAMMA_S2_ONLY, as `s2`). */
static int same(double a, double b) { return a == b || (isnan(a) && isnan(b)); }
static void test_no_estimates(ewdls_gamma_table *full, const ewdls_db *db) {
  ewdls_gamma_table *v = NULL, *vs = NULL, *fs = NULL;
  int s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL | EWDLS_GAMMA_NO_ESTIMATES, &v);
  if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_DIST | EWDLS_GAMMA_S2_ONLY | EWDLS_GAMMA_NO_ESTIMATES, &vs);
  if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_DIST | EWDLS_GAMMA_S2_ONLY, &fs);
  EWDLS_CHECK(s == 0, "no-estimates load: %s", ewdls_status_message());
  EWDLS_CHECK(!s && (ewdls_gamma_table_what(v) & EWDLS_GAMMA_VALUES_ONLY), "NO_ESTIMATES implies VALUES_ONLY");
  double kd0 = 0, kd1 = 0;
  if (!s) s = ewdls_gamma_axis(full, 0, &kd0, &kd1, NULL);
  int nbad = 0, nerr = 0, n = 0;
  const double kds[] = {kd0, 0.6, 1.7, 2.0, 3.1, kd1}; /* the ends are nodes, the others between */
  for (size_t k = 0; !s && k < sizeof kds / sizeof *kds; k++)
    for (double qperp = -7.5; qperp <= 7.5 && !s; qperp += 2.5)
      for (double qpar = 0.5; qpar <= 11.5 && !s; qpar += 1.5) {
        ewdls_gamma_parts a, b;
        ewdls_gamma_dist da, db2;
        s = ewdls_gamma_eval(full, kds[k], qpar, qperp, 0.1, &a);
        if (!s) s = ewdls_gamma_eval(v, kds[k], qpar, qperp, 0.1, &b);
        if (!s) s = ewdls_gamma_eval_dist(fs, kds[k], qpar, qperp, &da);
        if (!s) s = ewdls_gamma_eval_dist(vs, kds[k], qpar, qperp, &db2);
        EWDLS_CHECK(s == 0, "eval at kd %g qpar %g qperp %g: %s", kds[k], qpar, qperp, ewdls_status_message());
        if (s) break;
        n++;
        const ewdls_result *ra[] = {&a.gamma1, &a.gamma2, &a.gamma, &a.s2, &a.sw, &a.dist.h_par, &a.dist.h_perp,
                                    &a.dist.h_i, &a.dist.h_r, &a.dist.s2_dist, &a.self.g1_par, &a.self.g2_perp,
                                    &a.self.h2self_par, &a.self.s2_self, &da.s2_dist};
        const ewdls_result *rb[] = {&b.gamma1, &b.gamma2, &b.gamma, &b.s2, &b.sw, &b.dist.h_par, &b.dist.h_perp,
                                    &b.dist.h_i, &b.dist.h_r, &b.dist.s2_dist, &b.self.g1_par, &b.self.g2_perp,
                                    &b.self.h2self_par, &b.self.s2_self, &db2.s2_dist};
        for (size_t j = 0; j < sizeof ra / sizeof *ra; j++) nbad += !same(ra[j]->val, rb[j]->val);
        /* errors: NaN where the distinct part enters (entries 1..9, 14), the full ones elsewhere */
        for (size_t j = 1; j < 10; j++) nerr += !isnan(rb[j]->err);
        nerr += !isnan(db2.s2_dist.err) + !same(a.gamma1.err, b.gamma1.err) + !same(a.self.g2_perp.err, b.self.g2_perp.err);
      }
  EWDLS_CHECK(n == 6 * 7 * 8 && nbad == 0, "no-estimates values differ from the full path: %d of %d points x 15", nbad, n);
  EWDLS_CHECK(nerr == 0, "no-estimates errors: %d not NaN (distinct part) or not the full self-part error", nerr);
  ewdls_gamma_table_free(v);
  ewdls_gamma_table_free(vs);
  ewdls_gamma_table_free(fs);
}

/* EWDLS_GAMMA_KEEP_SLICES (every slice kept from the start) against the default (the first
 * kd's window streamed, slices kept from the second kd on): the same values and errors to the
 * bit, at a first kd, a second one sharing part of its window, and the first again. */
static void test_keep_slices(const ewdls_db *db) {
  ewdls_gamma_table *a = NULL, *b = NULL;
  int s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &a);
  if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL | EWDLS_GAMMA_KEEP_SLICES, &b);
  EWDLS_CHECK(s == 0, "keep-slices load: %s", ewdls_status_message());
  int n = 0, bad = 0;
  const double kds[] = {1.7, 1.3, 3.1, 1.7};
  for (size_t k = 0; !s && k < sizeof kds / sizeof *kds; k++)
    for (double qpar = 0.5; qpar <= 11.5 && !s; qpar += 2.5, n++) {
      ewdls_gamma_parts pa, pb;
      s = ewdls_gamma_eval(a, kds[k], qpar, 1.2, 0.1, &pa);
      if (!s) s = ewdls_gamma_eval(b, kds[k], qpar, 1.2, 0.1, &pb);
      EWDLS_CHECK(s == 0, "keep-slices eval: %s", ewdls_status_message());
      bad += !(pa.gamma.val == pb.gamma.val && pa.gamma.err == pb.gamma.err && pa.s2.val == pb.s2.val &&
               pa.s2.err == pb.s2.err && pa.dist.h_r.val == pb.dist.h_r.val && pa.dist.h_r.err == pb.dist.h_r.err);
    }
  EWDLS_CHECK(n == 4 * 5 && bad == 0, "streamed and kept slices differ at %d of %d points", bad, n);
  ewdls_gamma_table_free(a);
  ewdls_gamma_table_free(b);
}

/* ewdls_gamma_table_qperp_range (a hint: plans on the hint's Q_perp nodes only) against a
 * table without it: every value and error equal to the bit, for points in the hint (one
 * qperp, a range, negative qperp), outside it (the slice rebuilt on the whole grid) and back,
 * with and without estimates, and a new hint; refusals of a NaN or empty range. */
static void test_qperp_range(const ewdls_db *db) {
  const unsigned flags[] = {EWDLS_GAMMA_ALL, EWDLS_GAMMA_ALL | EWDLS_GAMMA_VALUES_ONLY,
                            EWDLS_GAMMA_ALL | EWDLS_GAMMA_NO_ESTIMATES};
  for (size_t f = 0; f < sizeof flags / sizeof *flags; f++) {
    ewdls_gamma_table *a = NULL, *b = NULL;
    int s = ewdls_gamma_table_load(db, flags[f], &a);
    if (!s) s = ewdls_gamma_table_load(db, flags[f], &b);
    if (!s) s = ewdls_gamma_table_qperp_range(b, 1.2, 1.2);
    EWDLS_CHECK(s == 0, "qperp-range load: %s", ewdls_status_message());
    /* kd, qperp: the hint's qperp, then outside it, back in, another kd; then a range hint */
    const double pts[][2] = {{1.7, 1.2}, {1.7, 1.2}, {1.7, 3.5}, {1.7, 1.2}, {2.9, 1.2}, {2.9, -1.2},
                             {2.9, 0.0}, {1.3, -2.0}, {1.3, 0.4}, {1.3, 2.5}, {1.3, 7.9}};
    int n = 0, bad = 0;
    for (size_t k = 0; !s && k < sizeof pts / sizeof *pts; k++) {
      if (k == 7) s = ewdls_gamma_table_qperp_range(b, -2.0, 2.5); /* a new hint: a range across 0 */
      for (double qpar = 0.5; qpar <= 11.5 && !s; qpar += 0.75, n++) {
        ewdls_gamma_parts pa, pb;
        s = ewdls_gamma_eval(a, pts[k][0], qpar, pts[k][1], 0.1, &pa);
        if (!s) s = ewdls_gamma_eval(b, pts[k][0], qpar, pts[k][1], 0.1, &pb);
        EWDLS_CHECK(s == 0, "qperp-range eval: %s", ewdls_status_message());
        bad += !(same(pa.gamma.val, pb.gamma.val) && same(pa.gamma.err, pb.gamma.err) && same(pa.s2.val, pb.s2.val) &&
                 same(pa.s2.err, pb.s2.err) && same(pa.dist.h_r.val, pb.dist.h_r.val) &&
                 same(pa.dist.h_r.err, pb.dist.h_r.err) && same(pa.dist.h_i.val, pb.dist.h_i.val) &&
                 same(pa.dist.h_i.err, pb.dist.h_i.err) && same(pa.dist.h_par.err, pb.dist.h_par.err));
      }
    }
    EWDLS_CHECK(n == 11 * 15 && bad == 0, "flags 0x%x: with and without the qperp hint differ at %d of %d points",
                flags[f], bad, n);
    ewdls_gamma_table_free(a);
    ewdls_gamma_table_free(b);
  }
  ewdls_gamma_table *t = NULL;
  int s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &t);
  EWDLS_CHECK(s == 0, "load: %s", ewdls_status_message());
  EWDLS_CHECK(ewdls_gamma_table_qperp_range(t, 2.0, 1.0) == EWDLS_EINVAL, "empty qperp range accepted");
  EWDLS_CHECK(ewdls_gamma_table_qperp_range(t, NAN, 1.0) == EWDLS_EINVAL, "NaN qperp range accepted");
  EWDLS_CHECK(ewdls_gamma_table_qperp_range(NULL, 0.0, 1.0) == EWDLS_EINVAL, "NULL table accepted");
  ewdls_gamma_table_free(t);
  ewdls_status_clear();
}

int main(int argc, char **argv) {
  ewdls_status_init();
  if (argc >= 3 && strcmp(argv[1], "--write-fixture") == 0) {
    double slice = 0;
    int synthetic = 0;
    const fixture_grid *gr = &SMALL;
    for (int i = 3; i < argc; i++) {
      if (strcmp(argv[i], "--slice") == 0 && i + 1 < argc) slice = atof(argv[++i]);
      else if (strcmp(argv[i], "--synthetic") == 0) synthetic = 1;
      else if (strcmp(argv[i], "--full") == 0) gr = &FULL;
    }
    int s = write_fixture(argv[2], slice, synthetic, gr);
    if (s) fprintf(stderr, "test_gamma: fixture: %s\n", ewdls_status_message());
    return s ? EXIT_FAILURE : EXIT_SUCCESS;
  }
  EWDLS_CHECK(ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &ws) == EWDLS_SUCCESS,
              "structure workspace: %s", ewdls_status_message());
  char dir[] = "/tmp/test_gamma.XXXXXX", fix[64], syn[64], slice[64];
  if (!mkdtemp(dir)) {
    fprintf(stderr, "mkdtemp failed\n");
    return EXIT_FAILURE;
  }
  snprintf(fix, sizeof fix, "%s/fixture.h5", dir);
  snprintf(syn, sizeof syn, "%s/synthetic.h5", dir);
  snprintf(slice, sizeof slice, "%s/slice.h5", dir);
  int s = write_fixture(fix, 0, 0, &SMALL);
  if (!s) s = write_fixture(syn, 0, 1, &SMALL);
  if (!s) s = write_fixture(slice, 2.0, 0, &SMALL);
  EWDLS_CHECK(s == 0, "fixtures: %s", ewdls_status_message());
  for (int synthetic = 0; synthetic < 2 && !s; synthetic++) {
    ewdls_db *db = NULL;
    ewdls_gamma_table *t = NULL;
    s = ewdls_db_open(synthetic ? syn : fix, &db);
    if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &t);
    EWDLS_CHECK(s == 0, "load: %s", ewdls_status_message());
    if (!s) {
      if (!synthetic) test_dist_accuracy(t), test_refusals(t), test_slice_exact(t, db), test_values_only(t, db),
                      test_no_estimates(t, db), test_keep_slices(db), test_qperp_range(db);
      test_gamma_values(t, db, synthetic);
      test_symmetry(t, synthetic);
      test_isosbestic(t, synthetic);
    }
    ewdls_gamma_table_free(t);
    ewdls_db_close(db);
  }
  if (!s) test_loading(fix, slice);
  unlink(fix), unlink(syn), unlink(slice), rmdir(dir);
  ewdls_structure_workspace_free(ws);
  return ewdls_test_finish();
}
