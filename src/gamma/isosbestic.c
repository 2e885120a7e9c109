/* isosbestic.c: isosbestic points (docs/derivations/gamma.md §4) on the /h2 interpolants (ewdls_gamma.h).
 *
 * Normalised by its self (Q -> infinity) value, a quantity X = X_self + phi X_dist crosses
 * 1 where its distinct part X_dist vanishes (to first order in phi the normalisation
 * X_self = X1 + phi X2_self does not depend on Q).  So the point is a zero of the stored
 * distinct part, divided by S1 here (same zeros, the form the plans hold).
 * docs/derivations/gamma.md §4. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>

#include "gamma_internal.h"
#include "gsl_internal.h"

/* Samples per stored grid cell when looking for the peak and the sign change: the
 * spline is a cubic in each cell, so 4 samples resolve its extrema and zeros unless two
 * zeros share a quarter of a cell (not the case on the generator's grids, whose cells,
 * 0.1 in Q_par d and 0.2 in Q_perp d, are far below the period 2 pi of the oscillation). */
#define SUB 4
/* Brent's method stops when the bracket is below ROOT_TOL (in Q d): 1e-10 is 10^4
 * below the interpolation error of the /h2 tables (docs/interpolation.md §4: ~1e-6 at
 * best), so it never dominates the error estimate. */
#define ROOT_TOL 1e-10
#define ROOT_MAXITER 200
/* Slope at the root by central differences with step SLOPE_STEP x the sample spacing:
 * the spline is smooth within a cell, and 1e-3 keeps the truncation error (h^2 f''') at
 * ~1e-6 relative while rounding (1e-16/1e-3 h) stays negligible. */
#define SLOPE_STEP 1e-3

static const char *const QNAME[EWDLS_GAMMA_NQ] = {"S", "H_par", "H_perp", "H_I", "H_R"};

const char *ewdls_gamma_quantity_name(ewdls_gamma_quantity q) {
  return (unsigned)q < EWDLS_GAMMA_NQ ? QNAME[q] : "?";
}

/* The scanned function: the 2-D (qperp, qpar) plan of the slice at kd. */
typedef struct {
  const ewdls_interp_plan *plan;
  double fixed;
  ewdls_gamma_scan scan;
} scan_fn;

static void point(const scan_fn *p, double x, double out[2]) {
  out[0] = p->scan == EWDLS_GAMMA_SCAN_QPERP ? x : p->fixed;
  out[1] = p->scan == EWDLS_GAMMA_SCAN_QPERP ? p->fixed : x;
}

static double value_at(const scan_fn *p, double x) {
  double pt[2], v;
  point(p, x, pt);
  return ewdls_interp_value_only(p->plan, pt, &v) ? NAN : v;
}

static double f_value(double x, void *params) { return value_at(params, x); }

/* Sample positions: the scanned stored nodes (qperp >= 0 when the axis is symmetric)
 * with SUB - 1 points inside every cell, increasing. */
static double *samples(const ewdls_gamma_table *t, ewdls_gamma_scan scan, size_t *m) {
  const int k = scan == EWDLS_GAMMA_SCAN_QPERP ? 1 : 2;
  const size_t n = t->n[k];
  const double *x = t->node[k];
  const int rev = n > 1 && x[1] < x[0];
  *m = (n - 1) * SUB + 1;
  double *s = malloc(*m * sizeof *s);
  if (!s) return NULL;
  for (size_t i = 0; i + 1 < n; i++) {
    const double a = x[rev ? n - 1 - i : i], b = x[rev ? n - 2 - i : i + 1];
    for (int j = 0; j < SUB; j++) s[i * SUB + j] = a + (b - a) * j / SUB;
  }
  s[*m - 1] = x[rev ? 0 : n - 1];
  return s;
}

static int refine(scan_fn *p, double lo, double hi, double *root, double *width) {
  gsl_function F = {f_value, p};
  gsl_root_fsolver *s = EWDLS_GSL_ALLOC(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!s) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the root solver");
  /* set refuses a bracket without a sign change or a non-finite value, iterate a
   * non-finite value: through the guard both come back as statuses */
  int st = EWDLS_GSL(gsl_root_fsolver_set(s, &F, lo, hi)), it = 0;
  while (!st && it++ < ROOT_MAXITER) {
    if ((st = EWDLS_GSL(gsl_root_fsolver_iterate(s)))) break;
    lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
    if (gsl_root_test_interval(lo, hi, ROOT_TOL, 0.0) == GSL_SUCCESS) break;
  }
  *root = gsl_root_fsolver_root(s);
  *width = hi - lo;
  gsl_root_fsolver_free(s);
  if (st || it > ROOT_MAXITER)
    return ewdls_status_set(EWDLS_EFAILED, "isosbestic: Brent's method failed (%s)", st ? gsl_strerror(st) : "iterations");
  return EWDLS_SUCCESS;
}

/* Error of the root: the interpolant's error estimate over |slope| plus the bracket. */
static int root_error(const scan_fn *p, double root, double width, double spacing, double lo, double hi,
                      double *err) {
  double pt[2];
  ewdls_result r;
  point(p, root, pt);
  int s = ewdls_interp_eval_result(p->plan, pt, &r);
  if (s) return s;
  const double h = SLOPE_STEP * spacing, a = fmax(lo, root - h), b = fmin(hi, root + h);
  const double slope = (value_at(p, b) - value_at(p, a)) / (b - a);
  *err = (slope != 0 && isfinite(slope) ? r.err / fabs(slope) : INFINITY) + width;
  return EWDLS_SUCCESS;
}

int ewdls_gamma_isosbestic(ewdls_gamma_table *t, double kd, ewdls_gamma_scan scan, double fixed,
                           ewdls_gamma_quantity q, ewdls_gamma_crossing *out) {
  if (!t || !(t->what & EWDLS_GAMMA_DIST))
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded without the distinct-part (/h2) tables");
  if ((unsigned)q >= EWDLS_GAMMA_NQ) return ewdls_status_set(EWDLS_EINVAL, "isosbestic: unknown quantity %d", (int)q);
  if (!gamma_has_quantity(t, gamma_plan_of(q)))
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded with S2_dist only");
  if (scan != EWDLS_GAMMA_SCAN_QPAR && scan != EWDLS_GAMMA_SCAN_QPERP)
    return ewdls_status_set(EWDLS_EINVAL, "isosbestic: unknown scan %d", (int)scan);
  *out = (ewdls_gamma_crossing){0, {NAN, NAN}, NAN, NULL};
  ewdls_interp_plan *const *plans;
  int s = gamma_slice(t, kd, NAN, &plans); /* a scan over the grid: the whole plans */
  if (s) return s;
  scan_fn p = {plans[gamma_plan_of(q)], fixed, scan};
  size_t m = 0;
  double *x = samples(t, scan, &m), *f = malloc(m * sizeof *f);
  if (!x || !f) {
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory for the isosbestic scan");
    goto done;
  }
  /* The first sample with the full check, so that a kd or fixed value outside the grid
   * comes back as EWDLS_ERANGE with the interpolation module's message. */
  double pt[2], fmax_abs = 0;
  for (size_t j = 0; j < m && !s; j++) {
    point(&p, x[j], pt);
    s = ewdls_interp_value_only(p.plan, pt, &f[j]);
    fmax_abs = fmax(fmax_abs, fabs(f[j]));
  }
  if (s) goto done;
  if (m < 2) {
    out->note = "the scanned axis has a single node";
    goto done;
  }
  if (fmax_abs == 0) {
    out->note = "identically zero along the scan";
    goto done;
  }
  /* First structure peak: first local maximum of the distinct part with a positive value
   * (S, H_par, H_perp: the normalised function's peak above 1); H_I, H_R have no self
   * part and no sign fixed by physics here: first local maximum of the modulus.  At
   * qperp = 0 on a symmetric axis the first sample is a local maximum if it exceeds the
   * second (its mirror image is the same value), except for H_R, which vanishes there. */
  const int modulus = q == EWDLS_GAMMA_Q_H_I || q == EWDLS_GAMMA_Q_H_R;
  const int origin_ok = scan == EWDLS_GAMMA_SCAN_QPERP && t->qperp_sym && q != EWDLS_GAMMA_Q_H_R;
  size_t peak = m;
  for (size_t j = 0; j + 1 < m && peak == m; j++) {
    const double g = modulus ? fabs(f[j]) : f[j], gn = modulus ? fabs(f[j + 1]) : f[j + 1];
    const int left_ok = j > 0 ? g >= (modulus ? fabs(f[j - 1]) : f[j - 1]) : origin_ok;
    if (g > 0 && g > gn && left_ok) peak = j;
  }
  if (peak == m) {
    out->note = "no structure peak within the grid";
    goto done;
  }
  out->peak = x[peak];
  const double sign = f[peak] > 0 ? 1.0 : -1.0;
  size_t k = peak;
  while (k + 1 < m && sign * f[k + 1] > 0) k++;
  if (k + 1 == m) {
    out->note = "no zero right of the first structure peak within the grid";
    goto done;
  }
  double root = x[k + 1], width = 0;
  if (f[k + 1] != 0 && (s = refine(&p, x[k], x[k + 1], &root, &width))) goto done;
  double err;
  if ((s = root_error(&p, root, width, x[k + 1] - x[k], x[0], x[m - 1], &err))) goto done;
  out->found = 1;
  out->x = (ewdls_result){root, err};
done:
  free(x);
  free(f);
  return s;
}
