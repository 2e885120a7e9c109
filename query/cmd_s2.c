/* cmd_s2.c: `ewdls-query s2 --kd K --qperp QP --qpar LIST`: S1, S2_self, S2_dist
 * (docs/derivations/structure.md §2-3).  Path (docs/query.md): S1, S2_self closed forms; S2_dist interpolated
 * from the database's /h2 tables (src/gamma, the same numbers `gamma` and `h2` use), or,
 * for a database without /h2, computed directly by the structure module (1-D quadrature). */
#include <math.h>
#include <stdlib.h>

#include "ewdls_structure.h"
#include "query_common.h"
#include "query_output.h"
#include "query_plot.h"

static const char PROG[] = "ewdls-query s2";

static int run(query_run *q) {
  int s = EWDLS_SUCCESS;
  double kd, qperp, *qpar = NULL;
  size_t n = 0;
  ewdls_structure_workspace *w = NULL;
  ewdls_gamma_table *gt = NULL;
  static const char *const required[] = {"kd", "qperp", "qpar"};
  double *ys = NULL; /* --plot: S1, S2_self, S2_dist along the scan */
  const char *plot = query_run_value(q, "plot");
  if ((s = ewdls_cli_require(q->opts, q->nopts, required, 3)) || (s = query_positive_kd(q->opts, q->nopts, &kd)) ||
      (s = query_plot_option(plot)))
    goto done;
  if ((s = ewdls_cli_parse_double("--qperp", query_run_value(q, "qperp"), &qperp))) goto done;
  if ((s = ewdls_cli_parse_list("--qpar", query_run_value(q, "qpar"), 0.0, &qpar, &n))) goto done;
  for (size_t i = 0; i < n; i++)
    if (!(qpar[i] > 0)) {
      s = ewdls_status_set(EWDLS_EINVAL, "--qpar: %g must be positive (the Q_par = 0 forward term is excluded)",
                           qpar[i]);
      goto done;
    }
  if ((s = query_run_open_db(q))) goto done;
  /* kd and qperp in every row (a saved file stands on its own); the error columns
   * always: printed with --errors, else they set the table's digits */
  const char *names[] = {"kd", "qperp", "qpar", "S1", "S2_self", "S2_dist", "S1_err", "S2_self_err", "S2_dist_err"};
  static const char *const units[] = {"1", "1", "1", "1", "1", "1"};
  if ((s = ewdls_cli_table_alloc(9, names, &q->t)) || (s = query_set_units(q->t, 6, names, units))) goto done;
  query_fold(q->t, 2, names);
  query_h2_bound bound;
  if (!q->out.errors) query_h2_bounds(q->db, &bound);
  if (ewdls_db_has(q->db, EWDLS_SCHEMA_H2)) {
    if ((s = query_gamma_load(q->db, EWDLS_GAMMA_DIST | EWDLS_GAMMA_S2_ONLY | query_gamma_error_flags(&q->out), &gt)))
      goto done; /* S2_dist alone: a fifth of the /h2 bytes (docs/query.md "Cost") */
    if ((s = query_gamma_check(gt, 0, "--kd", &kd, 1)) || (s = query_gamma_check(gt, 1, "--qperp", &qperp, 1)) ||
        (s = query_gamma_check(gt, 2, "--qpar", qpar, n)) ||
        (s = ewdls_gamma_table_qperp_range(gt, qperp, qperp))) /* plans on its nodes only (the same results) */
      goto done;
  } else {
    if ((s = ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &w))) goto done;
  }
  ewdls_result s1, self;
  if ((s = ewdls_structure_s1(kd, &s1))) goto done;
  if ((s = ewdls_structure_s2_self(kd, &self))) goto done;
  if (plot && !(ys = malloc(6 * n * sizeof *ys))) { /* values, then errors (the bands) */
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    ewdls_result dist;
    ewdls_gamma_dist d;
    if (gt) {
      if ((s = ewdls_gamma_eval_dist(gt, kd, qpar[i], qperp, &d))) goto done;
      if (!q->out.errors) query_dist_add_bound(&bound, kd, &d);
      dist = d.s2_dist;
    } else if ((s = ewdls_structure_s2_dist(kd, qpar[i], qperp, w, &dist))) {
      goto done;
    }
    double row[9] = {kd, qperp, qpar[i], s1.val, self.val, dist.val, s1.err, self.err, dist.err};
    if ((s = ewdls_cli_table_add_row(q->t, row))) goto done;
    if (plot) {
      ys[i] = s1.val, ys[n + i] = self.val, ys[2 * n + i] = dist.val;
      ys[3 * n + i] = s1.err, ys[4 * n + i] = self.err, ys[5 * n + i] = dist.err;
    }
  }
  if (plot) {
    /* bands with the per-point errors (--errors) only, not the global max_abs_err bound */
    const int e = q->out.errors;
    const query_curve curves[3] = {{"S⁽¹⁾", ys, e ? ys + 3 * n : NULL},
                                   {"S⁽²⁾_self", ys + n, e ? ys + 4 * n : NULL},
                                   {"S⁽²⁾_dist", ys + 2 * n, e ? ys + 5 * n : NULL}};
    char title[96];
    snprintf(title, sizeof title, "structure factor terms at κd = %g, Q⊥d = %g", kd, qperp);
    if ((s = query_plot_curves(plot, title, "Q∥d", "S (dimensionless; S⁽²⁾ per unit φ)", n, qpar, 3, curves)))
      goto done;
  }
done:
  ewdls_structure_workspace_free(w);
  ewdls_gamma_table_free(gt);
  free(qpar);
  free(ys);
  return s;
}

int query_cmd_s2(int argc, char **argv) {
  ewdls_cli_option opts[] = {
      {"kd", 1, "K", "kappa d (> 0)", NULL},
      {"qperp", 1, "QP", "Q_perp d", NULL},
      {"qpar", 1, "LIST", "Q_par d values (> 0): a,b,c or start:stop:step", NULL},
      {"plot", 1, "FILE", "also draw S1, S2_self, S2_dist against Q_par d into FILE.svg or FILE.png", NULL},
      QUERY_OPTS_OUTPUT,
  };
  return query_run_command(
      argc, argv, PROG, opts, sizeof opts / sizeof *opts,
      "ewdls-query s2 --kd K --qperp QP --qpar LIST [--plot FILE] [--errors] [--format FMT]\n"
      "                      [--digits N] [--db FILE]",
      "Structure factor of hard spheres at a hard wall to first order in phi:\n"
      "S_w = S1 + phi (S2_self + S2_dist) (docs/derivations/structure.md §2-3; forward delta(Q_par)\n"
      "term dropped).  S1 = exp(-kd/2) carries the EWDLS normalisation.\n"
      "S2_dist is interpolated from the database's /h2 tables (no extrapolation\n"
      "outside the stored grid); a database without /h2 falls back to the direct\n"
      "quadrature (src/cluster/ewdls_structure.h).",
      run);
}
