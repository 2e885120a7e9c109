/* cmd_h2.c: `ewdls-query h2 --kd K --qperp QP --qpar LIST` (or a Q_perp scan): the
 * distinct parts H2_dist (par, perp, H_I, H_R) and S2_dist per unit phi
 * (docs/derivations/distinct-part.md §1, docs/derivations/structure.md §3),
 * with --self the first-order H1 = S1 G1 and H2_self = S1 G2 + G1 S2_self
 * (docs/derivations/gamma.md §2).  Path (docs/query.md): interpolated from /h2 (divided
 * by S1, ewdls_gamma.h); H1, H2_self from G1 (direct) and G2 (/g2). */
#include <stdio.h>
#include <stdlib.h>

#include "query_common.h"
#include "query_output.h"
#include "query_plot.h"

static const char PROG[] = "ewdls-query h2";

static const char *const DIST[] = {"H_par", "H_perp", "H_I", "H_R", "S2_dist"};
static const char *const SELF[] = {"H1_par", "H1_perp", "H2self_par", "H2self_perp"};
#define NDIST 5
#define NSELF 4

static int run(query_run *q) {
  int s = EWDLS_SUCCESS;
  query_scan sc = {0};
  ewdls_gamma_table *gt = NULL;
  double *ys = NULL; /* --plot: the NDIST distinct parts along the scan */
  const int self = query_run_value(q, "self") != NULL;
  const char *plot = query_run_value(q, "plot");
  if ((s = query_scan_options(q->opts, q->nopts, &sc)) || (s = query_plot_option(plot))) goto done;
  if (plot && sc.nkd > 1) {
    s = ewdls_status_set(EWDLS_EINVAL, "--plot: one --kd per picture (%zu given)", sc.nkd);
    goto done;
  }
  if ((s = query_run_open_db(q))) goto done;
  if ((s = query_gamma_load(q->db, (self ? EWDLS_GAMMA_ALL : EWDLS_GAMMA_DIST) | query_gamma_error_flags(&q->out) |
                                      (sc.nkd > 1 ? EWDLS_GAMMA_KEEP_SLICES : 0u), &gt))) goto done;
  if ((s = query_scan_check(gt, &sc)) || (s = query_scan_hint(gt, &sc))) goto done;
  if (self && (s = query_gamma_check(gt, -1, "--kd", sc.kds, sc.nkd))) goto done;
  const char *names[NDIST + NSELF], *units[NDIST + NSELF];
  size_t nres = 0;
  for (int i = 0; i < NDIST; i++) units[nres] = i < 4 ? QUERY_UNIT_MU0 : "1", names[nres++] = DIST[i];
  for (int i = 0; self && i < NSELF; i++) units[nres] = QUERY_UNIT_MU0, names[nres++] = SELF[i];
  /* kd in every row (a saved file stands on its own); errors always, shown with --errors */
  static const char *const keys[] = {"kd", "qpar", "qperp"}, *const one[] = {"1", "1", "1"};
  if ((s = query_result_table(3, keys, nres, names, 1, &q->t)) || (s = query_set_units(q->t, nres, names, units)) ||
      (s = query_set_units(q->t, 3, keys, one)))
    goto done;
  query_fold(q->t, 3, keys);
  query_h2_bound bound;
  if (!q->out.errors) query_h2_bounds(q->db, &bound);
  const size_t npts = sc.scan_qperp ? sc.nqperp : sc.nqpar;
  if (plot && !(ys = malloc(2 * NDIST * npts * sizeof *ys))) { /* values, then errors (the bands) */
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t ik = 0; ik < sc.nkd; ik++) {
    ewdls_gamma_self g = {.s1 = {0, 0}}; /* all zero unless --self */
    if (self && (s = ewdls_gamma_eval_self(gt, sc.kds[ik], &g))) goto done;
    for (size_t i = 0; i < npts; i++) {
      const double kv[3] = {sc.kds[ik], sc.qpar[sc.scan_qperp ? 0 : i], sc.qperp[sc.scan_qperp ? i : 0]};
      ewdls_gamma_dist d;
      if ((s = ewdls_gamma_eval_dist(gt, kv[0], kv[1], kv[2], &d))) goto done;
      if (!q->out.errors) query_dist_add_bound(&bound, kv[0], &d);
      const ewdls_result r[NDIST + NSELF] = {d.h_par,  d.h_perp,  d.h_i,         d.h_r,         d.s2_dist,
                                             g.h1_par, g.h1_perp, g.h2self_par, g.h2self_perp};
      if ((s = query_result_row(q->t, 3, kv, nres, r, 1))) goto done;
      for (int c = 0; plot && c < NDIST; c++) ys[c * npts + i] = r[c].val, ys[(NDIST + c) * npts + i] = r[c].err;
    }
  }
  if (plot) {
    query_curve curves[NDIST];
    /* bands with the per-point errors (--errors) only, not the global max_abs_err bound */
    for (int c = 0; c < NDIST; c++)
      curves[c] = (query_curve){DIST[c], ys + c * npts, q->out.errors ? ys + (NDIST + c) * npts : NULL};
    char title[128];
    snprintf(title, sizeof title, "distinct parts per unit φ at κd = %g, %s = %g", sc.kd, sc.scan_qperp ? "Q∥d" : "Q⊥d",
             sc.scan_qperp ? sc.qpar[0] : sc.qperp[0]);
    if ((s = query_plot_curves(plot, title, sc.scan_qperp ? "Q⊥d" : "Q∥d", "H⁽²⁾_dist [μ₀], S⁽²⁾_dist [1]", npts,
                               sc.scan_qperp ? sc.qperp : sc.qpar, NDIST, curves)))
      goto done;
  }
done:
  ewdls_gamma_table_free(gt);
  query_scan_free(&sc);
  free(ys);
  return s;
}

int query_cmd_h2(int argc, char **argv) {
  ewdls_cli_option opts[] = {
      QUERY_OPTS_SCAN,
      {"self", 0, "", "add H1 = S1 G1 and H2_self = S1 G2 + G1 S2_self (par, perp)", NULL},
      {"plot", 1, "FILE", "also draw H_par, H_perp, H_I, H_R, S2_dist against the scan (one kd) into FILE.svg|.png",
       NULL},
      QUERY_OPTS_OUTPUT,
  };
  return query_run_command(
      argc, argv, PROG, opts, sizeof opts / sizeof *opts,
      "ewdls-query h2 --kd LIST --qperp QP --qpar LIST [--self] [--plot FILE] [--errors] [--format FMT]\n"
      "                      [--digits N] [--db FILE]   (or --qpar QP --qperp LIST: a Q_perp scan)",
      "Distinct parts of the near-wall hydrodynamic function and structure factor per\n"
      "unit phi (docs/derivations/distinct-part.md), interpolated from the /h2 tables (units mu0;\n"
      "H_I = 2 Im H_zx, H_R = 2 Re H_xz, odd in Q_perp; S2_dist dimensionless, EWDLS\n"
      "normalisation S1 = exp(-kd/2)).  --self adds H1 = S1 G1 and H2_self =\n"
      "S1 G2 + G1 S2_self.  No extrapolation outside the stored grid.",
      run);
}
