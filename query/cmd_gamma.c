/* cmd_gamma.c: `ewdls-query gamma`: Gamma = Gamma1 + phi Gamma2 along a Q_par or Q_perp
 * scan (docs/conventions.md §2-3; src/gamma, docs/derivations/gamma.md), and the helpers the
 * gamma-module subcommands (gamma, h2, isosbestic, s2) share.
 * Path (docs/query.md): G1 direct, G2 interpolated from /g2, the distinct parts
 * interpolated from /h2 (ewdls_gamma.h says why). */
#define _POSIX_C_SOURCE 200809L /* strdup, strcasecmp */

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "ewdls_gamma.h"
#include "ewdls_plot.h"
#include "query_common.h"
#include "query_output.h"
#include "query_plot.h"

static const char PROG[] = "ewdls-query gamma";

/* ---------------------------------------------------------------- shared helpers */

/* A failure of the library, re-worded to name the option the user can act on. */
static int name_option(int s, const char *opt) {
  if (!s) return EWDLS_SUCCESS;
  char msg[600];
  snprintf(msg, sizeof msg, "%s", ewdls_status_message());
  return ewdls_status_set(s, "%s: %s", opt, msg);
}

int query_gamma_load(const ewdls_db *db, unsigned what, ewdls_gamma_table **t) {
  return name_option(ewdls_gamma_table_load(db, what, t), "--db");
}

/* The same slack as the interpolation module (docs/interpolation.md §1: 1e-12 of the
 * axis span absorbs rounding of stored nodes and of start:stop:step lists). */
#define RANGE_SLACK 1e-12


/* v printed with the fewest digits (at least %g's 6) that tell it apart from the bounds lo
 * and hi, so a message never reads "10 is outside [0.1, 10]". */
static void distinct(double v, double lo, double hi, char *buf, size_t n) {
  for (int p = 6; p <= 17; p++) {
    char a[40], b[40];
    snprintf(buf, n, "%.*g", p, v);
    snprintf(a, sizeof a, "%.*g", p, lo);
    snprintf(b, sizeof b, "%.*g", p, hi);
    if (strcmp(buf, a) && strcmp(buf, b)) return;
  }
}

int query_gamma_check(const ewdls_gamma_table *t, int axis, const char *opt, const double *v, size_t n) {
  const char *const where[] = {EWDLS_SCHEMA_G2_KD, ewdls_schema_h2_axes[0], ewdls_schema_h2_axes[1],
                               ewdls_schema_h2_axes[2]};
  double lo, hi;
  size_t nn;
  int s = ewdls_gamma_axis(t, axis, &lo, &hi, &nn);
  if (s) return s;
  const double slack = RANGE_SLACK * (hi > lo ? hi - lo : fabs(lo));
  for (size_t i = 0; i < n; i++)
    if (!(v[i] >= lo - slack && v[i] <= hi + slack)) {
      char shown[40];
      distinct(v[i], lo, hi, shown, sizeof shown);
      if (nn == 1)
        return ewdls_status_set(EWDLS_ERANGE, "%s: %s is not the single stored value %g of %s (no extrapolation)", opt,
                                shown, lo, where[axis + 1]);
      return ewdls_status_set(EWDLS_ERANGE, "%s: %s is outside the stored grid [%g, %g] of %s (no extrapolation)", opt,
                              shown, lo, hi, where[axis + 1]);
    }
  return EWDLS_SUCCESS;
}

int query_scan_options(const ewdls_cli_option *opts, size_t nopts, query_scan *sc) {
  memset(sc, 0, sizeof *sc);
  int s;
  const char *kd = ewdls_cli_value(opts, nopts, "kd"), *qpar = ewdls_cli_value(opts, nopts, "qpar"),
             *qperp = ewdls_cli_value(opts, nopts, "qperp");
  if (!kd) return ewdls_status_set(EWDLS_EINVAL, "--kd: required");
  if ((s = ewdls_cli_parse_list("--kd", kd, 0.0, &sc->kds, &sc->nkd))) return s;
  for (size_t i = 0; i < sc->nkd; i++)
    if (!(sc->kds[i] > 0)) return ewdls_status_set(EWDLS_EINVAL, "--kd: %g must be positive", sc->kds[i]);
  sc->kd = sc->kds[0];
  if (!qperp) return ewdls_status_set(EWDLS_EINVAL, "--qperp: required");
  if (!qpar) return ewdls_status_set(EWDLS_EINVAL, "--qpar: required");
  /* Lists of any sign for Q_perp (the tables are even/odd in it): parse with no lower bound. */
  if ((s = ewdls_cli_parse_list("--qperp", qperp, -INFINITY, &sc->qperp, &sc->nqperp))) return s;
  if ((s = ewdls_cli_parse_list("--qpar", qpar, 0.0, &sc->qpar, &sc->nqpar))) return s;
  if (sc->nqpar > 1 && sc->nqperp > 1)
    return ewdls_status_set(EWDLS_EINVAL, "--qperp: a list is allowed for only one of --qpar, --qperp");
  sc->scan_qperp = sc->nqperp > 1;
  return EWDLS_SUCCESS;
}

int query_scan_hint(ewdls_gamma_table *t, const query_scan *sc) {
  double lo = sc->qperp[0], hi = sc->qperp[0];
  for (size_t i = 1; i < sc->nqperp; i++) lo = fmin(lo, sc->qperp[i]), hi = fmax(hi, sc->qperp[i]);
  return ewdls_gamma_table_qperp_range(t, lo, hi);
}

void query_scan_free(query_scan *sc) {
  free(sc->kds);
  free(sc->qpar);
  free(sc->qperp);
  memset(sc, 0, sizeof *sc);
}

int query_scan_check(const ewdls_gamma_table *t, const query_scan *sc) {
  int s = query_gamma_check(t, 0, "--kd", sc->kds, sc->nkd);
  if (!s) s = query_gamma_check(t, 1, "--qperp", sc->qperp, sc->nqperp);
  if (!s) s = query_gamma_check(t, 2, "--qpar", sc->qpar, sc->nqpar);
  return s;
}

/* Above this phi the first-order virial approximation of Gamma is known to fail
 * (Liu et al., Soft Matter 11, 7316 (2015): virial vs simulations and experiment);
 * below 0.5 the answer is still given. */
#define PHI_WARN 0.25
#define PHI_MAX 0.5

int query_phi_list(const char *text, double **phi, size_t *n, double *phi_max) {
  if (!text) return ewdls_status_set(EWDLS_EINVAL, "--phi: required");
  int s = ewdls_cli_parse_list("--phi", text, 0.0, phi, n);
  if (s) return s;
  *phi_max = 0;
  for (size_t i = 0; i < *n; i++) {
    if (!((*phi)[i] < PHI_MAX)) {
      const double v = (*phi)[i];
      if (v >= 1.0 && v / 100.0 < PHI_MAX) /* 10 (%) for 0.1 */
        return ewdls_status_set(EWDLS_EINVAL, "--phi: %g: phi is a volume fraction, not a percentage (%g %% is --phi %g)",
                                v, v, v / 100.0);
    {
      char shown[40];
      distinct(v, 0.0, PHI_MAX, shown, sizeof shown);
      return ewdls_status_set(EWDLS_EINVAL, "--phi: %s outside [0, %g) (first-order virial expansion)", shown, PHI_MAX);
    }
    }
    *phi_max = fmax(*phi_max, (*phi)[i]);
  }
  return EWDLS_SUCCESS;
}

void query_phi_warn(const char *prog, double phi_max) {
  if (phi_max > PHI_WARN)
    fprintf(stderr, "%s: warning: --phi: %g above %g, where the virial approximation is known to fail (Liu et al. 2015)\n",
            prog, phi_max, PHI_WARN);
}

int query_result_table(size_t nkeys, const char *const *keys, size_t nres, const char *const *res, int errors,
                       ewdls_cli_table **t) {
  const size_t nc = nkeys + nres * (errors ? 2 : 1);
  char **names = calloc(nc, sizeof *names);
  int ok = names != NULL, s;
  *t = NULL;
  for (size_t i = 0; ok && i < nkeys; i++) ok = (names[i] = strdup(keys[i])) != NULL;
  for (size_t i = 0; ok && i < nres; i++) {
    ok = (names[nkeys + i] = strdup(res[i])) != NULL;
    if (ok && errors) {
      const size_t len = strlen(res[i]) + 5;
      ok = (names[nkeys + nres + i] = malloc(len)) != NULL;
      if (ok) snprintf(names[nkeys + nres + i], len, "%s_err", res[i]);
    }
  }
  s = ok ? ewdls_cli_table_alloc(nc, (const char *const *)names, t)
         : ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  for (size_t i = 0; names && i < nc; i++) free(names[i]);
  free(names);
  return s;
}

int query_result_row(ewdls_cli_table *t, size_t nkeys, const double *keys, size_t nres, const ewdls_result *r,
                     int errors) {
  double row[QUERY_MAX_COLS];
  if (nkeys + 2 * nres > QUERY_MAX_COLS) return ewdls_status_set(EWDLS_EINVAL, "too many columns");
  for (size_t i = 0; i < nkeys; i++) row[i] = keys[i];
  for (size_t i = 0; i < nres; i++) {
    row[nkeys + i] = r[i].val;
    if (errors) row[nkeys + nres + i] = r[i].err;
  }
  return ewdls_cli_table_add_row(t, row);
}

int query_plot_option(const char *path) {
  if (!path) return EWDLS_SUCCESS;
  const char *dot = strrchr(path, '.');
  if (!*path || !dot || (strcasecmp(dot, ".svg") != 0 && strcasecmp(dot, ".png") != 0)) {
    char shown[128];
    ewdls_cli_printable(path, shown, sizeof shown);
    return ewdls_status_set(EWDLS_EINVAL, "--plot: '%s' must end in .svg or .png", shown);
  }
  return EWDLS_SUCCESS;
}

int query_plot_write(const char *path, const ewdls_plot_spec *spec) {
  return name_option(ewdls_plot_write(path, spec), "--plot");
}

/* ---------------------------------------------------------------- gamma */

/* Result columns: always, with --sw, with --h. */
static const char *const BASE[] = {"Gamma1", "Gamma2", "Gamma"};
static const char *const SW[] = {"S1", "S2_self", "S2_dist", "Sw"};
static const char *const HS[] = {"H1_par", "H1_perp", "H2self_par", "H2self_perp", "H_par", "H_perp", "H_I", "H_R"};
#define NBASE 3
#define NSW 4
#define NHS 8

/* Gamma against Q d (or, with --plot-x q2, its square), one curve per phi.  Against Q d
 * the phi curves separate visibly; against Q^2 the Gamma1 ~ Q^2 part makes them a
 * nearly common straight line. */
static int plot_gamma(const char *path, const query_scan *sc, const double *phi, size_t nphi, const double *gam,
                      const double *gam_err, int squared) {
  const size_t n = sc->scan_qperp ? sc->nqperp : sc->nqpar;
  const double *q = sc->scan_qperp ? sc->qperp : sc->qpar;
  if (nphi > EWDLS_PLOT_MAX_SERIES)
    return ewdls_status_set(EWDLS_EINVAL, "--plot: at most %d phi values in one picture", EWDLS_PLOT_MAX_SERIES);
  double *x = malloc(n * sizeof *x);
  char (*label)[48] = malloc(nphi * sizeof *label);
  query_curve curves[EWDLS_PLOT_MAX_SERIES];
  if (!x || !label) {
    free(x), free(label);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) x[i] = squared ? q[i] * q[i] : q[i];
  for (size_t p = 0; p < nphi; p++) {
    snprintf(label[p], sizeof label[p], "φ = %g", phi[p]);
    curves[p] = (query_curve){label[p], gam + p * n, gam_err ? gam_err + p * n : NULL};
  }
  char title[128];
  if (sc->scan_qperp)
    snprintf(title, sizeof title, "Γ = Γ⁽¹⁾ + φΓ⁽²⁾ at κd = %g, Q∥d = %g", sc->kd, sc->qpar[0]);
  else
    snprintf(title, sizeof title, "Γ = Γ⁽¹⁾ + φΓ⁽²⁾ at κd = %g, Q⊥d = %g", sc->kd, sc->qperp[0]);
  const char *xl = sc->scan_qperp ? (squared ? "(Q⊥d)²" : "Q⊥d") : (squared ? "(Q∥d)²" : "Q∥d");
  int s = query_plot_curves(path, title, xl, "Γ [D₀/d²]", n, x, nphi, curves);
  free(x);
  free(label);
  return s;
}

static int run(query_run *q) {
  int s = EWDLS_SUCCESS;
  query_scan sc = {0};
  double *phi = NULL, *gam = NULL, phi_max = 0;
  size_t nphi = 0;
  ewdls_gamma_table *gt = NULL;
  const char *plot = query_run_value(q, "plot");
  const int sw = query_run_value(q, "sw") != NULL, hs = query_run_value(q, "h") != NULL;
  if ((s = query_scan_options(q->opts, q->nopts, &sc))) goto done;
  if ((s = query_phi_list(query_run_value(q, "phi"), &phi, &nphi, &phi_max))) goto done;
  if ((s = query_plot_option(plot))) goto done;
  const char *plot_x = query_run_value(q, "plot-x");
  if (plot_x && strcmp(plot_x, "q") != 0 && strcmp(plot_x, "q2") != 0) {
    s = ewdls_status_set(EWDLS_EINVAL, "--plot-x: '%.32s' is not one of q, q2", plot_x);
    goto done;
  }
  if ((s = query_run_open_db(q))) goto done;
  if ((s = query_gamma_load(q->db, EWDLS_GAMMA_ALL | query_gamma_error_flags(&q->out) | (sc.nkd > 1 ? EWDLS_GAMMA_KEEP_SLICES : 0u), &gt))) goto done;
  if ((s = query_scan_check(gt, &sc)) || (s = query_scan_hint(gt, &sc))) goto done;
  if ((s = query_gamma_check(gt, -1, "--kd", sc.kds, sc.nkd))) goto done;
  if (plot && sc.nkd > 1) {
    s = ewdls_status_set(EWDLS_EINVAL, "--plot: one --kd per picture (%zu given)", sc.nkd);
    goto done;
  }
  const char *names[NBASE + NSW + NHS], *units[NBASE + NSW + NHS];
  size_t nres = 0;
  for (int i = 0; i < NBASE; i++) units[nres] = QUERY_UNIT_RATE, names[nres++] = BASE[i];
  for (int i = 0; sw && i < NSW; i++) units[nres] = "1", names[nres++] = SW[i];
  for (int i = 0; hs && i < NHS; i++) units[nres] = QUERY_UNIT_MU0, names[nres++] = HS[i];
  /* every row carries the fixed parameters too, so that a saved CSV stands on its own */
  static const char *const keys[] = {"kd", "phi", "qpar", "qperp"};
  const size_t nkeys = 4;
  const size_t npts = sc.scan_qperp ? sc.nqperp : sc.nqpar;
  query_h2_bound bound;
  if (!q->out.errors) query_h2_bounds(q->db, &bound);
  /* the error columns always: printed with --errors, else they set the table's digits */
  static const char *const one[] = {"1", "1", "1", "1"};
  if ((s = query_result_table(nkeys, keys, nres, names, 1, &q->t)) || (s = query_set_units(q->t, nres, names, units)) ||
      (s = query_set_units(q->t, nkeys, keys, one)))
    goto done;
  query_fold(q->t, nkeys, keys);
  if (!(gam = malloc(2 * sc.nkd * nphi * npts * sizeof *gam))) { /* values, then errors (the band of --plot) */
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t ik = 0; ik < sc.nkd; ik++)
  for (size_t p = 0; p < nphi; p++)
    for (size_t i = 0; i < npts; i++) {
      const double kd = sc.kds[ik];
      const double qpar = sc.qpar[sc.scan_qperp ? 0 : i], qperp = sc.qperp[sc.scan_qperp ? i : 0];
      ewdls_gamma_parts o;
      if ((s = ewdls_gamma_eval(gt, kd, qpar, qperp, phi[p], &o))) goto done;
      if (!q->out.errors) query_gamma_add_bound(&bound, kd, qpar, qperp, phi[p], &o);
      gam[(ik * nphi + p) * npts + i] = o.gamma.val;
      gam[(sc.nkd * nphi + ik * nphi + p) * npts + i] = o.gamma.err;
      ewdls_result r[NBASE + NSW + NHS];
      size_t k = 0;
      r[k++] = o.gamma1, r[k++] = o.gamma2, r[k++] = o.gamma;
      if (sw) r[k++] = o.self.s1, r[k++] = o.self.s2_self, r[k++] = o.dist.s2_dist, r[k++] = o.sw;
      if (hs) {
        r[k++] = o.self.h1_par, r[k++] = o.self.h1_perp, r[k++] = o.self.h2self_par, r[k++] = o.self.h2self_perp;
        r[k++] = o.dist.h_par, r[k++] = o.dist.h_perp, r[k++] = o.dist.h_i, r[k++] = o.dist.h_r;
      }
      const double kv[4] = {kd, phi[p], qpar, qperp};
      if ((s = query_result_row(q->t, nkeys, kv, k, r, 1))) goto done;
    }
  /* error bands with the per-point errors (--errors) only: without them the errors are the
   * database's global max_abs_err bound, which says nothing about a point */
  if (plot && (s = plot_gamma(plot, &sc, phi, nphi, gam, q->out.errors ? gam + sc.nkd * nphi * npts : NULL,
                              plot_x && strcmp(plot_x, "q2") == 0)))
    goto done;
  query_phi_warn(PROG, phi_max);
done:
  ewdls_gamma_table_free(gt);
  query_scan_free(&sc);
  free(phi);
  free(gam);
  return s;
}

int query_cmd_gamma(int argc, char **argv) {
  ewdls_cli_option opts[] = {
      QUERY_OPTS_SCAN,
      QUERY_OPT_PHI,
      {"sw", 0, "", "add S1, S2_self, S2_dist and Sw = S1 + phi S2", NULL},
      {"h", 0, "", "add H1, H2_self (par, perp) and the distinct H_par, H_perp, H_I, H_R (mu0)", NULL},
      {"plot", 1, "FILE", "also draw Gamma vs Q d (one curve per phi) into FILE.svg or FILE.png", NULL},
      {"plot-x", 1, "AXIS", "x axis of --plot: q (Q d, default) or q2 ((Q d)^2)", NULL},
      QUERY_OPTS_OUTPUT,
  };
  return query_run_command(
      argc, argv, PROG, opts, sizeof opts / sizeof *opts,
      "ewdls-query gamma --kd LIST --qperp QP --qpar LIST --phi LIST [--sw] [--h] [--plot FILE [--plot-x q|q2]]\n"
      "                         [--errors] [--format FMT] [--digits N] [--db FILE]\n"
      "                         (or --qpar QP --qperp LIST: a Q_perp scan)",
      "First cumulant of EWDLS near a hard wall to first order in phi, in D0/d^2:\n"
      "Gamma = Gamma1 + phi Gamma2 (docs/derivations/gamma.md §1-2),\n"
      "Gamma1 = Q_par^2 G1_par + (kd^2/4 + Q_perp^2) G1_perp,\n"
      "Gamma2 = sum_c w_c [G2_c + (H2dist_c - G1_c S2_dist)/S1] + [-(kd/2) Q_par H_I + Q_par Q_perp H_R]/S1.\n"
      "G1 computed directly, G2 from /g2, the distinct parts from /h2 (no extrapolation\n"
      "outside the stored grid).  Errors (--errors): stored + interpolation estimates;\n"
      "the omitted O(phi^2) is not included.  One row per (kd, phi, Q), kd outermost;\n"
      "every row carries kd, phi, qpar, qperp.",
      run);
}
