/* gamma.c: loading the tables and evaluating Gamma and its parts (ewdls_gamma.h).
 * Formulas and their derivation: docs/derivations/gamma.md. */
#include "ewdls_gamma.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ewdls_average.h"
#include "ewdls_interp.h"
#include "ewdls_schema.h"
#include "ewdls_structure.h"
#include "gamma_internal.h"

/* Rounding allowance of the few (< 20) floating-point operations combining the parts:
 * relative ROUND of the sum of the moduli of the terms (each operation rounds by at
 * most DBL_EPSILON/2, IEEE 754). */
#define ROUND (16 * DBL_EPSILON)

/* The /h2 data sets in plan order (enum dist_index = the schema's order, ewdls_schema.h). */
#define DIST_NAME ewdls_schema_h2_name
#define H2_AXES ewdls_schema_h2_axes
_Static_assert(DIST_N == EWDLS_SCHEMA_NH2, "enum dist_index follows ewdls_schema_h2_name");

static void slice_free(dist_slice *sl);

void ewdls_gamma_table_free(ewdls_gamma_table *t) {
  if (!t) return;
  for (int c = 0; c < 2; c++) ewdls_interp_plan_free(t->g2[c]), ewdls_interp_plan_free(t->g1[c]);
  for (int i = 0; i < DIST_N; i++) free(t->val[i]), free(t->err[i]);
  ewdls_interp_plan_free(t->kd_range);
  free(t->have);
  ewdls_db_close(t->db);
  if (t->slice) slice_free(t->slice);
  free(t->slice);
  for (int k = 0; k < 3; k++) free(t->node[k]);
  ewdls_average_workspace_free(t->avg);
  free(t->cache);
  free(t);
}

unsigned ewdls_gamma_table_what(const ewdls_gamma_table *t) { return t ? t->what : 0u; }

int ewdls_gamma_table_qperp_range(ewdls_gamma_table *t, double lo, double hi) {
  if (!t || !(t->what & EWDLS_GAMMA_DIST))
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded without the distinct-part (/h2) tables");
  if (!(lo <= hi)) return ewdls_status_set(EWDLS_EINVAL, "gamma table: qperp range [%g, %g] is empty or NaN", lo, hi);
  if (t->slice->windowed && !(lo >= t->slice->wlo && hi <= t->slice->whi)) slice_free(t->slice); /* plans too narrow */
  t->have_range = 1, t->qperp_lo = lo, t->qperp_hi = hi;
  return EWDLS_SUCCESS;
}

/* /g2 and, when the file has it, /g1 (G1_INTERP_MAX decides per query whether the
 * interpolant is used). */
static int load_self(const ewdls_db *db, ewdls_gamma_table *t) {
  const int s = ewdls_schema_load_g(db, t->g2, t->g1);
  if (s) return s;
  if (ewdls_average_workspace_alloc(&t->avg)) return EWDLS_ENOMEM;
  if (!(t->cache = calloc(1, sizeof *t->cache)))
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the G1 workspace");
  return EWDLS_SUCCESS;
}

/* Check one /h2 data set and its error (units, axes, shape [kd][qperp][qpar]) without
 * reading them: their kd slices are read when a query needs them (read_rows). */
static int check_dist(const ewdls_db *db, int i, const size_t want[3], int values_only) {
  const char *path = ewdls_schema_h2_path[i];
  char epath[80];
  snprintf(epath, sizeof epath, "%s_err", path);
  if (!ewdls_db_has(db, path) || !ewdls_db_has(db, epath))
    return ewdls_status_set(EWDLS_EFORMAT, "the database has no %s (build it with ewdls-gen build)",
                            ewdls_db_has(db, path) ? epath : path);
  int s = ewdls_schema_check_units(db, path, ewdls_schema_h2_units[i]);
  if (s) return s;
  char **axes = NULL;
  size_t naxes = 0, dims[EWDLS_DB_MAX_RANK], edims[EWDLS_DB_MAX_RANK];
  int rank = 0, erank = 0;
  if ((s = ewdls_db_axes(db, path, &axes, &naxes))) return s;
  int ok = naxes == 3;
  for (size_t k = 0; ok && k < 3; k++) ok = strcmp(axes[k], H2_AXES[k]) == 0;
  ewdls_db_strings_free(axes, naxes);
  if (!ok) return ewdls_status_set(EWDLS_EFORMAT, "%s: axes must be %s, %s, %s", path, H2_AXES[0], H2_AXES[1], H2_AXES[2]);
  if ((s = ewdls_db_shape(db, path, dims, &rank))) return s;
  if (values_only) { /* EWDLS_GAMMA_VALUES_ONLY: the error data set is never read */
    for (int k = 0; k < rank && k < EWDLS_DB_MAX_RANK; k++) edims[k] = dims[k];
    erank = rank;
  } else if ((s = ewdls_db_shape(db, epath, edims, &erank)))
    return s;
  ok = rank == 3 && erank == 3;
  for (int k = 0; ok && k < 3; k++) ok = dims[k] == want[k] && edims[k] == want[k];
  if (!ok) return ewdls_status_set(EWDLS_EFORMAT, "%s: shape does not match its axes [kd][qperp][qpar]", path);
  return EWDLS_SUCCESS;
}

/* The 2-D plan of one /h2 quantity at one kd from the collapsed values v and errors e
 * ([qperp][qpar]; NULL: none, EWDLS_GAMMA_NO_ESTIMATES).  Even quantities use the EVEN axis in qperp; H_R, odd in qperp
 * (docs/derivations/distinct-part.md §3), is mirrored here with a sign change onto a
 * linear axis [-max, max], so qperp = 0 is an interior node for it as well; its value at
 * qperp = 0 is 0 by oddness (a nonzero value there is moved into the error).  win: the
 * plans' qperp window (NULL: the whole grid; e is read on its rows only, gamma_slice). */
static int plan_slice(const ewdls_gamma_table *t, int i, const double *v, const double *e, const double *win,
                      ewdls_interp_plan **out) {
  const size_t np = t->n[1], nq = t->n[2];
  const int odd = i == DIST_HR && t->qperp_sym;
  ewdls_interp_axis ax[2] = {{"qperp", np, t->node[1], t->qperp_sym ? EWDLS_INTERP_EVEN : EWDLS_INTERP_LINEAR},
                             {"qpar", nq, t->node[2], EWDLS_INTERP_LINEAR}};
  if (!odd) return ewdls_interp_plan_alloc_window(DIST_NAME[i], 2, ax, v, e, win, out);
  const size_t npm = 2 * np - 1, off = np - 1;
  double *mv = malloc(npm * nq * sizeof *mv), *me = malloc(npm * nq * sizeof *me), *px = malloc(npm * sizeof *px);
  int s = EWDLS_SUCCESS;
  if (!mv || !me || !px) {
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 tables");
    goto done;
  }
  for (size_t b = 0; b < np; b++) {
    px[off + b] = t->node[1][b], px[off - b] = -t->node[1][b];
    for (size_t c = 0; c < nq; c++) {
      double val = v[b * nq + c], er = e ? e[b * nq + c] : 0.0;
      if (b == 0) er += fabs(val), val = 0.0;
      mv[(off + b) * nq + c] = val, mv[(off - b) * nq + c] = -val;
      if (e) me[(off + b) * nq + c] = er, me[(off - b) * nq + c] = er;
    }
  }
  ax[0] = (ewdls_interp_axis){"qperp", npm, px, EWDLS_INTERP_LINEAR};
  s = ewdls_interp_plan_alloc_window(DIST_NAME[i], 2, ax, mv, e ? me : NULL, win, out); /* the same nodes: same window */
done:
  free(mv);
  free(me);
  free(px);
  return s;
}

/* The /h2 axes and a check of the five grids; the grids themselves are read per kd slice
 * when a query needs them (read_rows), through a handle of our own on the open file (so
 * the caller may close db). */
static int load_dist(const ewdls_db *db, ewdls_gamma_table *t) {
  int s = EWDLS_SUCCESS;
  for (int k = 0; k < 3 && !s; k++) {
    size_t dims[EWDLS_DB_MAX_RANK];
    int rank = 0;
    if (!ewdls_db_has(db, H2_AXES[k]))
      return ewdls_status_set(EWDLS_EFORMAT, "the database has no %s (build it with ewdls-gen build)", H2_AXES[k]);
    if ((s = ewdls_db_read(db, H2_AXES[k], &t->node[k], dims, &rank))) return s;
    if (rank != 1) return ewdls_status_set(EWDLS_EFORMAT, "%s is not a 1-D axis", H2_AXES[k]);
    t->n[k] = dims[0];
    for (size_t j = 1; j < t->n[k]; j++)
      if (!(t->node[k][j] > t->node[k][j - 1]))
        return ewdls_status_set(EWDLS_EFORMAT, "%s is not increasing", H2_AXES[k]);
  }
  if (!(t->node[0][0] > 0)) return ewdls_status_set(EWDLS_EFORMAT, "%s has a node <= 0", H2_AXES[0]);
  if (t->n[0] > EWDLS_GAMMA_MAX_KD)
    return ewdls_status_set(EWDLS_EFORMAT, "%s has %zu nodes, more than %d", H2_AXES[0], t->n[0], EWDLS_GAMMA_MAX_KD);
  /* Q_perp symmetry (docs/derivations/distinct-part.md §3: S and H even in Q_perp, H_R odd) is used when the
   * stored axis starts at Q_perp = 0, as the generator writes it. */
  t->qperp_sym = t->node[1][0] == 0.0;
  const size_t nk = t->n[0], nl = t->n[1] * t->n[2];
  const int values_only = (t->what & EWDLS_GAMMA_VALUES_ONLY) != 0;
  for (int i = 0; i < DIST_N && !s; i++) {
    if (!gamma_has_quantity(t, i)) continue; /* EWDLS_GAMMA_S2_ONLY: the H grids are not read */
    if ((s = check_dist(db, i, t->n, values_only))) return s;
    /* filled slice by slice (t->have); pages of slices never read are never touched */
    if (!(t->val[i] = malloc(nk * nl * sizeof *t->val[i])) || (!values_only && !(t->err[i] = malloc(nk * nl * sizeof *t->err[i]))))
      return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 tables");
  }
  if (!(t->have = calloc(nk, 1)) || !(t->slice = calloc(1, sizeof *t->slice)))
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 tables");
  if ((s = ewdls_db_reopen(db, &t->db))) return s;
  /* A 1-D plan over the kd nodes, used only for its range check (the interp module's rules
   * and messages, src/interp/ewdls_interp.h "Domain"). */
  double *e = calloc(nk, sizeof *e);
  if (!e) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 tables");
  const ewdls_interp_axis ax = {"kd", nk, t->node[0], EWDLS_INTERP_LOG};
  s = ewdls_interp_plan_alloc(EWDLS_SCHEMA_H2, 1, &ax, e, NULL, &t->kd_range);
  free(e);
  return s;
}

/* Read kd slices a0 .. a0+na-1 of every loaded grid that are not in memory yet (one
 * hyperslab per grid and run of missing slices), divided by S1 = exp(-kd/2) at their node
 * (docs/interpolation.md §4: the raw tables carry exp(-kd/2), under-resolved in ln kd). */
static int read_rows(ewdls_gamma_table *t, size_t a0, size_t na) {
  const size_t nl = t->n[1] * t->n[2];
  int s = EWDLS_SUCCESS;
  for (size_t a = a0; a < a0 + na && !s;) {
    if (t->have[a]) {
      a++;
      continue;
    }
    size_t b = a;
    while (b < a0 + na && !t->have[b]) b++; /* run [a, b) */
    for (int i = 0; i < DIST_N && !s; i++) {
      if (!t->val[i]) continue;
      s = ewdls_db_read_rows(t->db, ewdls_schema_h2_path[i], a, b - a, t->val[i] + a * nl);
      if (!s && t->err[i]) {
        char epath[80];
        snprintf(epath, sizeof epath, "%s_err", ewdls_schema_h2_path[i]);
        s = ewdls_db_read_rows(t->db, epath, a, b - a, t->err[i] + a * nl);
      }
      for (size_t j = a; j < b && !s; j++) {
        const double inv_s1 = exp(0.5 * t->node[0][j]); /* 1/S1, docs/derivations/structure.md §2 */
        for (size_t l = 0; l < nl; l++) t->val[i][j * nl + l] *= inv_s1;
        for (size_t l = 0; t->err[i] && l < nl; l++) t->err[i][j * nl + l] *= inv_s1;
      }
    }
    for (size_t j = a; j < b && !s; j++) t->have[j] = 1;
    a = b;
  }
  return s;
}

/* Rows a0 .. a0+na-1 of grid i (and of its errors if ebuf) into buf (ebuf), divided by S1
 * at their node exactly as read_rows divides the kept slices. */
static int stream_rows(ewdls_gamma_table *t, int i, size_t a0, size_t na, double *buf, double *ebuf) {
  const size_t nl = t->n[1] * t->n[2];
  int s = ewdls_db_read_rows(t->db, ewdls_schema_h2_path[i], a0, na, buf);
  if (!s && ebuf) {
    char epath[80];
    snprintf(epath, sizeof epath, "%s_err", ewdls_schema_h2_path[i]);
    s = ewdls_db_read_rows(t->db, epath, a0, na, ebuf);
  }
  for (size_t r = 0; r < na && !s; r++) {
    const double inv_s1 = exp(0.5 * t->node[0][a0 + r]); /* 1/S1, docs/derivations/structure.md §2 */
    for (size_t l = 0; l < nl; l++) buf[r * nl + l] *= inv_s1;
    for (size_t l = 0; ebuf && l < nl; l++) ebuf[r * nl + l] *= inv_s1;
  }
  return s;
}

/* Along kd (docs/derivations/kd-stencil.md): the quintic Lagrange interpolant in
 * u = ln kd through the STENCIL_NODES = 6 nodes nearest the cell [u_i, u_i+1]
 * (i-2 .. i+3, shifted inwards at the ends), error O(h^6); the 4-node cubic, O(h^4) like
 * the spline it replaced, was measured 7x less accurate than that spline on the shipped
 * S2_dist, the quintic 2x more accurate (kd-stencil.md §3).  Its error estimate is the
 * interp module's rule (docs/interpolation.md §3, eq. 5-6) with this interpolant in place
 * of the spline: SAFETY x |p_m - p_{m+2}| at kd and at the cell centre, p_{m+2} the
 * Lagrange interpolant through the window of m + 2 nodes around the cell (error two
 * orders higher, so the difference is p_m's own error to leading order).  Short axes
 * take fewer nodes so that the reference exists wherever the axis has 5 or more (as in
 * src/interp): below 4 nodes all of them (3: the parabola, 2: the line, 1: the node) and
 * no estimate. */
#define STENCIL_NODES 6
#define REF_NODES (STENCIL_NODES + 2)
#define SAFETY 2.0

/* Nodes of the interpolant on an n-node axis (above). */
static size_t stencil_nodes(size_t n) {
  if (n >= REF_NODES) return STENCIL_NODES;
  if (n >= 6) return n - 2;
  return n < 4 ? n : 4;
}

static void lagrange(const double *u, size_t j0, size_t m, double x, double *w) {
  for (size_t r = 0; r < m; r++) {
    double num = 1.0, den = 1.0;
    for (size_t c = 0; c < m; c++)
      if (c != r) num *= x - u[j0 + c], den *= u[j0 + r] - u[j0 + c];
    w[r] = num / den;
  }
}

/* First node of the m-node window around cell i of an n-node axis. */
static size_t window_start(size_t i, size_t m, size_t n) {
  const size_t back = (m - 1) / 2;
  size_t j0 = i >= back ? i - back : 0;
  return j0 + m > n ? n - m : j0;
}

/* The kd stencil: nodes a0 .. a0+na-1 (the reference's window, which holds the
 * interpolant's), weights w of the interpolant at kd, dx and dc of interpolant minus
 * reference at kd and at the centre of its cell (zero when there is no estimate). */
typedef struct {
  size_t a0, na;
  double w[REF_NODES], dx[REF_NODES], dc[REF_NODES];
} kd_stencil;

static int kd_weights(const ewdls_gamma_table *t, double kd, kd_stencil *st) {
  int s = ewdls_interp_check(t->kd_range, &kd); /* NaN, outside the grid (with the range in the message) */
  if (s) return s;
  const size_t n = t->n[0];
  const double lo = t->node[0][0], hi = t->node[0][n - 1];
  kd = kd < lo ? lo : kd > hi ? hi : kd; /* within the range check's slack: on the end node */
  memset(st, 0, sizeof *st);
  double u[EWDLS_GAMMA_MAX_KD];
  for (size_t j = 0; j < n; j++) u[j] = log(t->node[0][j]);
  const double x = log(kd);
  size_t i = 0;
  while (i + 2 < n && x > u[i + 1]) i++; /* cell [u_i, u_i+1] */
  const size_t m = stencil_nodes(n), mr = m + 2 < n ? m + 2 : n;
  const size_t j0 = window_start(i, m, n), r0 = window_start(i, mr, n);
  double w[STENCIL_NODES];
  lagrange(u, j0, m, x, w);
  st->a0 = r0, st->na = mr;
  for (size_t r = 0; r < m; r++) st->w[j0 - r0 + r] = w[r];
  if (mr <= m) return EWDLS_SUCCESS; /* n < 5: no reference beyond the interpolant */
  const double xc = 0.5 * (u[i] + u[i + 1]);
  double wc[STENCIL_NODES], lx[REF_NODES], lc[REF_NODES];
  lagrange(u, j0, m, xc, wc);
  lagrange(u, r0, mr, x, lx);
  lagrange(u, r0, mr, xc, lc);
  for (size_t r = 0; r < mr; r++) st->dx[r] = -lx[r], st->dc[r] = -lc[r];
  for (size_t r = 0; r < m; r++) st->dx[j0 - r0 + r] += w[r], st->dc[j0 - r0 + r] += wc[r];
  return EWDLS_SUCCESS;
}

static void lines_free(dist_slice *sl) {
  for (int i = 0; i < DIST_N; i++) ewdls_interp_line_free(sl->line[i]), sl->line[i] = NULL;
  sl->have_line = 0;
}

static void slice_free(dist_slice *sl) {
  lines_free(sl);
  sl->seen = 0;
  for (int i = 0; i < DIST_N; i++) ewdls_interp_plan_free(sl->plan[i]), sl->plan[i] = NULL;
  sl->valid = 0, sl->windowed = 0;
}

/* The lines of the slice's plans at qperp when the scan stays on it: built at the second
 * point in a row with this qperp (a single point costs no line); NULL otherwise.  Lines
 * give the plans' own results to the bit (ewdls_interp_line_eval_n), so it does not matter
 * which points use them. */
static const ewdls_interp_line *const *slice_lines(dist_slice *sl, double qperp) {
  if (sl->have_line && sl->line_qperp == qperp) return (const ewdls_interp_line *const *)sl->line;
  const int again = sl->seen && sl->last_qperp == qperp;
  sl->seen = 1, sl->last_qperp = qperp;
  if (!again) return NULL;
  lines_free(sl);
  for (int i = 0; i < DIST_N; i++)
    if (sl->plan[i] && ewdls_interp_line_alloc(sl->plan[i], qperp, &sl->line[i])) {
      ewdls_status_clear(); /* out of memory or range: the plans' own path takes over */
      lines_free(sl);
      return NULL;
    }
  sl->have_line = 1, sl->line_qperp = qperp;
  return (const ewdls_interp_line *const *)sl->line;
}

/* Collapse every /h2 table along kd on the stencil: value = sum_j w_j y_j (at a node
 * the one weight 1, so the stored slice itself); error = sum_j |w_j| e_j (linear
 * propagation of the stored errors) + SAFETY max(|sum dx_j y_j|, |sum dc_j y_j|) (the
 * kd-axis interpolation estimate).  Only the stencil's kd slices are read. */
int gamma_slice(ewdls_gamma_table *t, double kd, double qperp, ewdls_interp_plan *const **plans) {
  dist_slice *sl = t->slice;
  /* the hint's window (clipped to the grid) when qperp lies in the hint, else the whole grid */
  const double glo = t->qperp_sym ? -t->node[1][t->n[1] - 1] : t->node[1][0], ghi = t->node[1][t->n[1] - 1];
  const int windowed = t->have_range && qperp >= t->qperp_lo && qperp <= t->qperp_hi && t->qperp_lo <= ghi &&
                       t->qperp_hi >= glo;
  if (sl->valid && sl->kd == kd && (!sl->windowed || windowed)) {
    *plans = sl->plan;
    return EWDLS_SUCCESS;
  }
  slice_free(sl);
  if (isnan(kd)) return ewdls_status_set(EWDLS_EINVAL, "kd is NaN");
  const double qwin[2] = {t->qperp_lo > glo ? t->qperp_lo : glo, t->qperp_hi < ghi ? t->qperp_hi : ghi};
  /* the stored qperp rows the window's plans read errors from: the estimate is computed there
   * alone (all rows without a window) */
  size_t ra = 0, nra = t->n[1];
  kd_stencil st;
  int s = EWDLS_SUCCESS;
  if (windowed) {
    const ewdls_interp_axis qax = {"qperp", t->n[1], t->node[1], t->qperp_sym ? EWDLS_INTERP_EVEN : EWDLS_INTERP_LINEAR};
    s = ewdls_interp_window_nodes(&qax, qwin, &ra, &nra);
  }
  if (!s) s = kd_weights(t, kd, &st);
  /* The first kd of a table streams its window through one scratch window (read and divided
   * by S1 as read_rows does: the same values) instead of keeping it, so a query at one kd (the
   * usual case) touches a fifth of the memory (docs/query.md "Cost"); with
   * EWDLS_GAMMA_KEEP_SLICES, and from the second kd on, the table keeps what it reads
   * (read_rows). */
  const int keep = (t->what & EWDLS_GAMMA_KEEP_SLICES) || t->slices_built > 0;
  if (!s && keep) s = read_rows(t, st.a0, st.na);
  if (s) return s;
  const size_t nl = t->n[1] * t->n[2];
  double *win = NULL, *ewin = NULL;
  if (!keep && (!(win = malloc(st.na * nl * sizeof *win)) || (t->err[DIST_S2] && !(ewin = malloc(st.na * nl * sizeof *ewin))))) {
    free(win);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 slice");
  }
  /* each stored kd plane is swept once in memory order; zero weights (off the stencil, or
   * at a node) are skipped.  Without stored errors (EWDLS_GAMMA_VALUES_ONLY) their sum is 0;
   * without estimates (EWDLS_GAMMA_NO_ESTIMATES) the values alone, by the same loop. */
  const int est = !(t->what & EWDLS_GAMMA_NO_ESTIMATES);
  double *v = malloc((est ? 4 : 1) * nl * sizeof *v), *e = v && est ? v + nl : NULL, *sx = e ? v + 2 * nl : NULL,
         *sc = e ? v + 3 * nl : NULL;
  const size_t l0 = ra * t->n[2], l1 = (ra + nra) * t->n[2]; /* the estimate's elements */
  if (!v) s = ewdls_status_set(EWDLS_ENOMEM, "out of memory for the /h2 slice");
  for (int i = 0; i < DIST_N && !s; i++) {
    if (!t->val[i]) continue; /* not loaded (EWDLS_GAMMA_S2_ONLY): no plan */
    if (!keep && (s = stream_rows(t, i, st.a0, st.na, win, t->err[i] ? ewin : NULL))) break;
    for (size_t l = 0; l < (est ? 4 : 1) * nl; l++) v[l] = 0.0;
    for (size_t r = 0; r < st.na; r++) {
      const size_t j = st.a0 + r;
      const double *y = keep ? t->val[i] + j * nl : win + r * nl;
      const double *ey = !t->err[i] ? NULL : keep ? t->err[i] + j * nl : ewin + r * nl;
      const double w = st.w[r], aw = fabs(w), dx = st.dx[r], dc = st.dc[r];
      if (est && w != 0.0 && (dx != 0.0 || dc != 0.0)) { /* the three sums in one sweep (each in the same order) */
        for (size_t l = 0; l < l0; l++) v[l] += w * y[l];
        for (size_t l = l0; l < l1; l++) v[l] += w * y[l], sx[l] += dx * y[l], sc[l] += dc * y[l];
        for (size_t l = l1; l < nl; l++) v[l] += w * y[l];
      } else {
        for (size_t l = 0; w != 0.0 && l < nl; l++) v[l] += w * y[l];
        for (size_t l = l0; est && (dx != 0.0 || dc != 0.0) && l < l1; l++) sx[l] += dx * y[l], sc[l] += dc * y[l];
      }
      for (size_t l = l0; est && ey && w != 0.0 && l < l1; l++) e[l] += aw * ey[l];
    }
    for (size_t l = l0; est && l < l1; l++) { /* fmax of two finite moduli, inline */
      const double ax = fabs(sx[l]), ac = fabs(sc[l]);
      e[l] = e[l] + SAFETY * (ax >= ac ? ax : ac);
    }
    s = plan_slice(t, i, v, e, windowed ? qwin : NULL, &sl->plan[i]);
  }
  free(v);
  free(win);
  free(ewin);
  if (s) {
    slice_free(sl);
    return s;
  }
  sl->valid = 1, sl->kd = kd;
  sl->windowed = windowed, sl->wlo = qwin[0], sl->whi = qwin[1];
  t->slices_built++;
  *plans = sl->plan;
  return EWDLS_SUCCESS;
}

int ewdls_gamma_table_load(const ewdls_db *db, unsigned what, ewdls_gamma_table **out) {
  *out = NULL;
  if (!db) return ewdls_status_set(EWDLS_EINVAL, "gamma table: no database");
  if (!(what & EWDLS_GAMMA_ALL) ||
      (what & ~(EWDLS_GAMMA_ALL | EWDLS_GAMMA_VALUES_ONLY | EWDLS_GAMMA_S2_ONLY | EWDLS_GAMMA_NO_ESTIMATES |
                EWDLS_GAMMA_KEEP_SLICES)))
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: bad flags 0x%x", what);
  if (what & EWDLS_GAMMA_NO_ESTIMATES) what |= EWDLS_GAMMA_VALUES_ONLY; /* no estimates: no stored errors either */
  ewdls_gamma_table *t = calloc(1, sizeof *t);
  if (!t) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the gamma table");
  t->what = what;
  int s = EWDLS_SUCCESS;
  if (what & EWDLS_GAMMA_SELF) s = load_self(db, t);
  if (!s && (what & EWDLS_GAMMA_DIST)) s = load_dist(db, t);
  if (s) {
    ewdls_gamma_table_free(t);
    return s;
  }
  *out = t;
  return EWDLS_SUCCESS;
}

static int need(const ewdls_gamma_table *t, unsigned what) {
  if (!t) return ewdls_status_set(EWDLS_EINVAL, "gamma table: NULL");
  if ((t->what & what) != what)
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded without the %s tables",
                            (what & ~t->what & EWDLS_GAMMA_DIST) ? "distinct-part (/h2)" : "self-part (/g2)");
  return EWDLS_SUCCESS;
}

int ewdls_gamma_axis(const ewdls_gamma_table *t, int axis, double *lo, double *hi, size_t *n) {
  if (axis == -1) {
    int s = need(t, EWDLS_GAMMA_SELF);
    return s ? s : ewdls_interp_axis_info(t->g2[0], 0, n, lo, hi);
  }
  if (axis < 0 || axis > 2) return ewdls_status_set(EWDLS_EINVAL, "gamma table: axis %d is not -1, 0, 1 or 2", axis);
  int s = need(t, EWDLS_GAMMA_DIST);
  if (s) return s;
  const size_t nn = t->n[axis];
  if (n) *n = nn;
  if (lo) *lo = axis == 1 && t->qperp_sym ? -t->node[1][nn - 1] : t->node[axis][0];
  if (hi) *hi = t->node[axis][nn - 1];
  return EWDLS_SUCCESS;
}

/* Product a b of two results: |a| eb + |b| ea + rounding. */
static ewdls_result mul(ewdls_result a, ewdls_result b) {
  const double v = a.val * b.val;
  return (ewdls_result){v, fabs(a.val) * b.err + fabs(b.val) * a.err + ROUND * fabs(v)};
}

static ewdls_result add(ewdls_result a, ewdls_result b) {
  const double v = a.val + b.val;
  return (ewdls_result){v, a.err + b.err + ROUND * (fabs(a.val) + fabs(b.val))};
}

/* G1 is interpolated from /g1 where the interpolant's error estimate (stored plus
 * interpolation, src/interp) is below G1_INTERP_MAX: on the 100-per-decade grid of
 * schema v2 it is ~1e-11, against 1e-4 for the G2 and H2 terms G1 is combined with, so
 * the direct average (46 ms per kd) is only used for older, coarser files and
 * outside the grid. */
#define G1_INTERP_MAX 1e-9

static int g1_interp(const ewdls_gamma_table *t, double kd, ewdls_result *par, ewdls_result *perp) {
  if (!t->g1[0] || !t->g1[1]) return 0;
  ewdls_result a, b;
  if (ewdls_interp_eval_result(t->g1[0], &kd, &a) || ewdls_interp_eval_result(t->g1[1], &kd, &b)) {
    ewdls_status_clear(); /* outside the grid: not an error here, the direct path takes over */
    return 0;
  }
  if (!(a.err <= G1_INTERP_MAX && b.err <= G1_INTERP_MAX)) return 0;
  *par = a, *perp = b;
  return 1;
}

/* The self part at kd (below), computed once per kd: a scan at one kd evaluates it at
 * every point, and it depends on kd alone. */
static int eval_self(ewdls_gamma_table *t, double kd, ewdls_gamma_self *o) {
  int s;
  memset(o, 0, sizeof *o);
  if ((s = ewdls_interp_eval_result(t->g2[0], &kd, &o->g2_par))) return s;
  if ((s = ewdls_interp_eval_result(t->g2[1], &kd, &o->g2_perp))) return s;
  s = g1_interp(t, kd, &o->g1_par, &o->g1_perp) ? EWDLS_SUCCESS : ewdls_average_g1(kd, t->avg, &o->g1_perp, &o->g1_par);
  if (s) return s;
  if ((s = ewdls_structure_s1(kd, &o->s1))) return s;
  if ((s = ewdls_structure_s2_self(kd, &o->s2_self))) return s;
  /* H1 = S1 G1 and H2_self = S1 G2 + G1 S2_self (docs/conventions.md §4 solved for H;
   * docs/derivations/gamma.md §2). */
  o->h1_par = mul(o->s1, o->g1_par);
  o->h1_perp = mul(o->s1, o->g1_perp);
  o->h2self_par = add(mul(o->s1, o->g2_par), mul(o->g1_par, o->s2_self));
  o->h2self_perp = add(mul(o->s1, o->g2_perp), mul(o->g1_perp, o->s2_self));
  return EWDLS_SUCCESS;
}

int ewdls_gamma_eval_self(ewdls_gamma_table *t, double kd, ewdls_gamma_self *o) {
  int s = need(t, EWDLS_GAMMA_SELF);
  if (s) return s;
  if (isnan(kd)) return ewdls_status_set(EWDLS_EINVAL, "kd is NaN");
  self_cache *c = t->cache;
  if (!(c->valid && c->kd == kd)) {
    c->valid = 0;
    if ((s = eval_self(t, kd, &c->v))) return s;
    c->kd = kd, c->valid = 1;
  }
  *o = c->v;
  return EWDLS_SUCCESS;
}

/* The five plans of a slice share their axes: the point is located once (on the first
 * loaded plan, whose name the range messages carry) and all plans are evaluated at it
 * together (ewdls_interp_locate, ewdls_interp_eval_at_n; bitwise what ewdls_interp_eval gives
 * on each plan alone).  With EWDLS_GAMMA_NO_ESTIMATES the spline alone, err NaN. */
int gamma_dist_scaled_all(ewdls_gamma_table *t, double kd, double qpar, double qperp, ewdls_result out[DIST_N]) {
  int s = need(t, EWDLS_GAMMA_DIST);
  if (s) return s;
  ewdls_interp_plan *const *p;
  if ((s = gamma_slice(t, kd, qperp, &p))) return s;
  const double x[2] = {qperp, qpar};
  const int est = !(t->what & EWDLS_GAMMA_NO_ESTIMATES);
  const ewdls_interp_plan *use[DIST_N];
  int which[DIST_N];
  size_t n = 0;
  for (int i = 0; i < DIST_N; i++) {
    out[i] = (ewdls_result){NAN, NAN}; /* stays for a plan not loaded (EWDLS_GAMMA_S2_ONLY) */
    if (p[i]) use[n] = p[i], which[n++] = i;
  }
  ewdls_interp_point pt;
  if (!n) return ewdls_status_set(EWDLS_EINVAL, "gamma table: no /h2 plan");
  const ewdls_interp_line *const *all = est ? slice_lines(t->slice, qperp) : NULL, *ln[DIST_N];
  for (size_t q = 0; all && q < n; q++) ln[q] = all[which[q]];
  if ((s = all ? ewdls_interp_line_locate(ln[0], x, &pt)
               : ewdls_interp_locate(use[0], x, est ? EWDLS_INTERP_WITH_ESTIMATE : EWDLS_INTERP_VALUE_ONLY, &pt)))
    return s;
  if (est) {
    ewdls_interp_value v[DIST_N];
    if ((s = all ? ewdls_interp_line_eval_n(ln, n, &pt, v) : ewdls_interp_eval_at_n(use, n, &pt, v))) return s;
    for (size_t q = 0; q < n; q++) out[which[q]] = (ewdls_result){v[q].val, v[q].err_data + v[q].err_interp};
  } else {
    double v[DIST_N];
    if ((s = ewdls_interp_value_at_n(use, n, &pt, v))) return s;
    for (size_t q = 0; q < n; q++) out[which[q]].val = v[q];
  }
  return EWDLS_SUCCESS;
}

int ewdls_gamma_eval_dist(ewdls_gamma_table *t, double kd, double qpar, double qperp, ewdls_gamma_dist *o) {
  ewdls_result r[DIST_N], s1;
  int s = gamma_dist_scaled_all(t, kd, qpar, qperp, r);
  if (!s) s = ewdls_structure_s1(kd, &s1);
  if (s) return s;
  o->h_par = mul(r[DIST_HPAR], s1);
  o->h_perp = mul(r[DIST_HPERP], s1);
  o->h_i = mul(r[DIST_HI], s1);
  o->h_r = mul(r[DIST_HR], s1);
  o->s2_dist = mul(r[DIST_S2], s1);
  return EWDLS_SUCCESS;
}

int ewdls_gamma_eval(ewdls_gamma_table *t, double kd, double qpar, double qperp, double phi,
                     ewdls_gamma_parts *o) {
  int s = need(t, EWDLS_GAMMA_ALL);
  if (s) return s;
  if (t->what & EWDLS_GAMMA_S2_ONLY) return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded with S2_dist only");
  if (isnan(qpar) || isnan(qperp) || isnan(phi)) return ewdls_status_set(EWDLS_EINVAL, "gamma: NaN argument");
  /* 0.5: beyond it the first-order virial form is meaningless (random close packing
   * ~0.64, and Liu et al. 2015 show failure already above ~0.25). */
  if (!(phi >= 0 && phi < 0.5)) return ewdls_status_set(EWDLS_EDOM, "phi = %g outside [0, 0.5)", phi);
  memset(o, 0, sizeof *o);
  ewdls_result d[DIST_N];
  if ((s = ewdls_gamma_eval_self(t, kd, &o->self))) return s;
  if ((s = gamma_dist_scaled_all(t, kd, qpar, qperp, d))) return s;
  const ewdls_result s1 = o->self.s1;
  o->dist.h_par = mul(d[DIST_HPAR], s1);
  o->dist.h_perp = mul(d[DIST_HPERP], s1);
  o->dist.h_i = mul(d[DIST_HI], s1);
  o->dist.h_r = mul(d[DIST_HR], s1);
  o->dist.s2_dist = mul(d[DIST_S2], s1);
  o->s2 = add(o->self.s2_self, o->dist.s2_dist);
  o->sw = add(s1, (ewdls_result){phi * o->s2.val, phi * o->s2.err});

  /* docs/derivations/gamma.md eq. (5), (7); all quantities per D0/d^2. */
  const double w[2] = {qpar * qpar, 0.25 * kd * kd + qperp * qperp}; /* par, perp */
  const ewdls_result g1[2] = {o->self.g1_par, o->self.g1_perp}, g2[2] = {o->self.g2_par, o->self.g2_perp};
  const ewdls_result hd[2] = {d[DIST_HPAR], d[DIST_HPERP]}, sd = d[DIST_S2];
  double v1 = 0, e1 = 0, v2 = 0, e2 = 0, mag1 = 0, mag2 = 0;
  for (int c = 0; c < 2; c++) {
    v1 += w[c] * g1[c].val;
    e1 += w[c] * g1[c].err;
    mag1 += w[c] * fabs(g1[c].val);
    /* G2_c + (H2dist_c - G1_c S2_dist)/S1, with hd, sd already divided by S1 */
    const double bracket = g2[c].val + hd[c].val - g1[c].val * sd.val;
    v2 += w[c] * bracket;
    e2 += w[c] * (g2[c].err + hd[c].err + g1[c].err * fabs(sd.val) + fabs(g1[c].val) * sd.err);
    mag2 += w[c] * (fabs(g2[c].val) + fabs(hd[c].val) + fabs(g1[c].val * sd.val));
  }
  /* Off-diagonal terms, sign of docs/derivations/experiment.md eq. (11) (H_I = 2 Im H_zx). */
  const double ci = -0.5 * kd * qpar, cr = qpar * qperp;
  v2 += ci * d[DIST_HI].val + cr * d[DIST_HR].val;
  e2 += fabs(ci) * d[DIST_HI].err + fabs(cr) * d[DIST_HR].err;
  mag2 += fabs(ci * d[DIST_HI].val) + fabs(cr * d[DIST_HR].val);
  o->gamma1 = (ewdls_result){v1, e1 + ROUND * mag1};
  o->gamma2 = (ewdls_result){v2, e2 + ROUND * mag2};
  o->gamma = add(o->gamma1, (ewdls_result){phi * v2, phi * o->gamma2.err});
  return EWDLS_SUCCESS;
}

int ewdls_gamma_dist_scaled(ewdls_gamma_table *t, ewdls_gamma_quantity q, double kd, double qpar,
                            double qperp, double *val) {
  int s = need(t, EWDLS_GAMMA_DIST);
  if (s) return s;
  if ((unsigned)q >= EWDLS_GAMMA_NQ) return ewdls_status_set(EWDLS_EINVAL, "gamma: unknown quantity %d", (int)q);
  if (!gamma_has_quantity(t, gamma_plan_of(q)))
    return ewdls_status_set(EWDLS_EINVAL, "gamma table: loaded with S2_dist only");
  ewdls_interp_plan *const *p;
  if ((s = gamma_slice(t, kd, qperp, &p))) return s;
  const double x[2] = {qperp, qpar};
  return ewdls_interp_value_only(p[gamma_plan_of(q)], x, val);
}
