/* interp.c: tensor-product not-a-knot cubic splines (docs/interpolation.md). */
#include "ewdls_interp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Relative slack (of the axis span) by which a query may sit outside the nodes
 * and still be taken as on the boundary: absorbs rounding of stored nodes such as
 * 0.1 * 10^2 = 10.000000000000002. */
#define RANGE_SLACK 1e-12

/* Error estimate (docs/interpolation.md §3): err_interp = SAFETY * |spline - p5|,
 * p5 the local Lagrange interpolant through REF_NODES = 6 nodes per axis (degree
 * 5, error O(h^6)).  The factor 2 covers the spline error as long as the
 * reference's own error is below half of it. */
#define EWDLS_INTERP_REF_NODES 6
#define EWDLS_INTERP_SAFETY 2.0

typedef struct {
  char name[64];
  size_t n;
  double *x;     /* original nodes */
  double *u;     /* mapped nodes, increasing: sign * (x or ln x) */
  double sign;   /* +1 for increasing nodes, -1 for decreasing */
  int log;
  int even;      /* mirrored about x = 0 (EWDLS_INTERP_EVEN): n = 2 n_user - 1 */
  size_t nuser;  /* nodes as given */
  double lo, hi; /* accepted query range (original coordinate) */
  /* Thomas factors of the not-a-knot system for M_1..M_{n-2} (n >= 4):
   * sub[k] * M_{k} + diag[k] * M_{k+1} + sup[k] * M_{k+2} = rhs_k, k = 0..n-3,
   * stored as cp[k] (modified super-diagonal) and dinv[k] (1/pivot). */
  double *sub, *cp, *dinv;
  /* Denominators of the reference rule's Lagrange weights, prod_{c != r} (u_{j+r} - u_{j+c}),
   * for every window start j of its width min(n, EWDLS_INTERP_REF_NODES): lden[j m + r],
   * computed once here in the order lagrange_weights would (so the same doubles). */
  double *lden;
} axis_t;

struct ewdls_interp_plan {
  char quantity[128];
  int rank;
  axis_t ax[EWDLS_INTERP_MAX_RANK];
  size_t ntot; /* elements of one block: nrow x stride[0] */
  size_t stride[EWDLS_INTERP_MAX_RANK];
  /* The axis-0 nodes kept, row0 .. row0+nrow-1 (all of them but for
   * ewdls_interp_plan_alloc_window), and that function's window (for messages). */
  size_t row0, nrow;
  double win[2];
  double *coef; /* 2^rank blocks of ntot: block S = second derivatives along the axes in S */
  double *err;  /* NULL or ntot stored errors */
  unsigned long long axes_id; /* fingerprint of the axes (axes_fingerprint) */
};

_Static_assert(EWDLS_INTERP_POINT_NODES >= EWDLS_INTERP_REF_NODES, "a point's rules hold the reference rule");

/* FNV-1a (64 bit) over the rank and, per axis, what locating a point reads: the node
 * count, the log flag, the direction, the nodes and the mapped nodes (so the range check
 * and the rules are the same).  Two plans with the same fingerprint locate every point
 * alike, so a point located on one is valid on the other (ewdls_interp_eval_at).  An
 * EVEN axis and the linear axis of the same mirrored nodes (src/gamma's H_R) agree. */
static unsigned long long axes_fingerprint(const ewdls_interp_plan *p) {
  unsigned long long h = 14695981039346656037ull; /* FNV offset basis */
  const unsigned long long prime = 1099511628211ull; /* FNV prime */
#define MIX(ptr, len)                                                    \
  for (size_t b_ = 0; b_ < (len); b_++) h = (h ^ ((const unsigned char *)(ptr))[b_]) * prime
  MIX(&p->rank, sizeof p->rank);
  for (int k = 0; k < p->rank; k++) {
    const axis_t *a = &p->ax[k];
    MIX(&a->n, sizeof a->n);
    MIX(&a->log, sizeof a->log);
    MIX(&a->sign, sizeof a->sign);
    MIX(a->x, a->n * sizeof *a->x);
    MIX(a->u, a->n * sizeof *a->u);
  }
#undef MIX
  return h;
}

static void axis_free(axis_t *a) {
  free(a->x);
  free(a->u);
  free(a->sub);
  free(a->cp);
  free(a->dinv);
  free(a->lden);
  memset(a, 0, sizeof *a);
}

void ewdls_interp_plan_free(ewdls_interp_plan *p) {
  if (!p) return;
  for (int k = 0; k < p->rank; k++) axis_free(&p->ax[k]);
  free(p->coef);
  free(p->err);
  free(p);
}

/* Set up one axis: copy, check, map, and factor the not-a-knot system.
 * Rows i = 1..n-2 of  h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = r_i,
 * with M_0 = ((h0+h1) M_1 - h0 M_2)/h1 and the mirror relation at the far end
 * substituted into the first and last rows (docs/interpolation.md, eq. 3). */
static int axis_init(axis_t *a, const ewdls_interp_axis *in, int k, const char *q) {
  if (in->name && *in->name)
    snprintf(a->name, sizeof a->name, "%s", in->name);
  else
    snprintf(a->name, sizeof a->name, "axis%d", k);
  size_t nu = in->n;
  if (nu < 1 || !in->x) return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s has no nodes", q, a->name);
  if (in->scale != EWDLS_INTERP_LINEAR && in->scale != EWDLS_INTERP_LOG && in->scale != EWDLS_INTERP_EVEN)
    return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s: unknown scale %d", q, a->name, (int)in->scale);
  a->log = in->scale == EWDLS_INTERP_LOG;
  a->even = in->scale == EWDLS_INTERP_EVEN;
  a->nuser = nu;
  size_t n = a->even ? 2 * nu - 1 : nu;
  a->n = n;
  a->x = malloc(n * sizeof *a->x);
  a->u = malloc(n * sizeof *a->u);
  if (!a->x || !a->u) return ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
  for (size_t i = 0; i < nu; i++) {
    double x = in->x[i];
    if (!isfinite(x))
      return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s: node %zu is not finite", q, a->name, i);
    if (a->log && !(x > 0))
      return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s: node %zu = %g must be positive on a log axis", q,
                              a->name, i, x);
  }
  if (a->even) {
    /* Nodes 0 = x_0 < x_1 < ... mirrored to -x_{nu-1} < ... < -x_1 < 0 < x_1 < ... */
    if (in->x[0] != 0.0 || nu < 2 || !(in->x[1] > 0))
      return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s: an even axis starts at 0 and increases", q, a->name);
    for (size_t i = 0; i < nu; i++) {
      a->x[nu - 1 + i] = in->x[i];
      a->x[nu - 1 - i] = -in->x[i];
    }
  } else {
    for (size_t i = 0; i < nu; i++) a->x[i] = in->x[i];
  }
  a->sign = (n >= 2 && a->x[1] < a->x[0]) ? -1.0 : 1.0;
  for (size_t i = 0; i < n; i++) a->u[i] = a->sign * (a->log ? log(a->x[i]) : a->x[i]);
  for (size_t i = 0; i + 1 < n; i++)
    if (!(a->u[i + 1] > a->u[i]))
      return ewdls_status_set(EWDLS_EINVAL, "%s: axis %s is not strictly monotonic at node %zu", q, a->name,
                              i + 1);
  a->lo = a->sign > 0 ? a->x[0] : a->x[n - 1];
  a->hi = a->sign > 0 ? a->x[n - 1] : a->x[0];
  {
    const size_t m = n < EWDLS_INTERP_REF_NODES ? n : EWDLS_INTERP_REF_NODES;
    if (!(a->lden = malloc((n - m + 1) * m * sizeof *a->lden))) return ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
    for (size_t j = 0; j + m <= n; j++)
      for (size_t r = 0; r < m; r++) {
        double den = 1.0;
        for (size_t c = 0; c < m; c++)
          if (c != r) den *= a->u[j + r] - a->u[j + c];
        a->lden[j * m + r] = den;
      }
  }
  if (n < 4) return EWDLS_SUCCESS;
  size_t m = n - 2;
  a->sub = malloc(m * sizeof *a->sub);
  a->cp = malloc(m * sizeof *a->cp);
  a->dinv = malloc(m * sizeof *a->dinv);
  if (!a->sub || !a->cp || !a->dinv) return ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
  const double *u = a->u;
  for (size_t r = 0; r < m; r++) {
    size_t i = r + 1;
    double hm = u[i] - u[i - 1], hp = u[i + 1] - u[i];
    double sub = hm, diag = 2.0 * (hm + hp), sup = hp;
    if (i == 1) { /* M_0 eliminated (not-a-knot at node 1) */
      diag = (hm + hp) * (hm + 2.0 * hp) / hp;
      sup = (hp * hp - hm * hm) / hp;
      sub = 0.0;
    }
    if (i == n - 2) { /* M_{n-1} eliminated (not-a-knot at node n-2); n >= 4: i != 1 */
      diag = (hm + hp) * (2.0 * hm + hp) / hm;
      sub = (hm * hm - hp * hp) / hm;
      sup = 0.0;
    }
    /* Forward elimination of the fixed matrix (diagonally dominant: stable). */
    double piv = diag - (r > 0 ? sub * a->cp[r - 1] : 0.0);
    a->sub[r] = sub;
    a->dinv[r] = 1.0 / piv;
    a->cp[r] = sup * a->dinv[r];
  }
  return EWDLS_SUCCESS;
}

/* The second derivatives M of the not-a-knot splines through nl <= BATCH lines at once:
 * line l is y[l ls + j s], j = 0..n-1, and its M at the nodes j = j0 .. j0+nj-1 is written to
 * M[l mls + (j - j0) s] (all nodes: j0 = 0, nj = n; ewdls_interp_plan_alloc_window keeps
 * fewer); scratch holds BATCH n doubles.  Each line's arithmetic is the same operations in
 * the same order whatever the other lines, j0 and nj are (bitwise the same M); the lines only
 * share the loops, so that the processor overlaps their elimination chains (each step of the
 * Thomas algorithm waits for the one before, docs/query.md "Cost"). */
#define BATCH 8
static void axis_second_derivatives_batch(const axis_t *a, const double *y, size_t s, size_t ls, size_t nl, double *M,
                                          size_t mls, size_t j0, size_t nj, double *scratch) {
  const size_t n = a->n;
  const double *u = a->u;
  if (n <= 3) { /* n <= 2: the line, M = 0; n = 3: the parabola, M = 2 f[u0, u1, u2] */
    for (size_t l = 0; l < nl; l++) {
      const double *yl = y + l * ls;
      double c = 0.0;
      if (n == 3) {
        const double h0 = u[1] - u[0], h1 = u[2] - u[1];
        c = 2.0 * ((yl[2 * s] - yl[s]) / h1 - (yl[s] - yl[0]) / h0) / (h0 + h1);
      }
      for (size_t j = j0; j < j0 + nj; j++) M[l * mls + (j - j0) * s] = c;
    }
    return;
  }
  const size_t m = n - 2;
  double *d = scratch; /* d[r BATCH + l] */
  for (size_t r = 0; r < m; r++) {
    const size_t i = r + 1;
    const double hm = u[i] - u[i - 1], hp = u[i + 1] - u[i];
    for (size_t l = 0; l < nl; l++) {
      const double *yl = y + l * ls;
      const double rhs = 6.0 * ((yl[(i + 1) * s] - yl[i * s]) / hp - (yl[i * s] - yl[(i - 1) * s]) / hm);
      d[r * BATCH + l] = (rhs - (r > 0 ? a->sub[r] * d[(r - 1) * BATCH + l] : 0.0)) * a->dinv[r];
    }
  }
  for (size_t r = m - 1; r-- > 0;)
    for (size_t l = 0; l < nl; l++) d[r * BATCH + l] -= a->cp[r] * d[(r + 1) * BATCH + l];
  const double h0 = u[1] - u[0], h1 = u[2] - u[1], hl = u[n - 1] - u[n - 2], hk = u[n - 2] - u[n - 3];
  const size_t jend = j0 + nj;
  for (size_t l = 0; l < nl; l++) {
    double *Ml = M + l * mls; /* node j at Ml[(j - j0) s] */
    for (size_t j = j0 > 1 ? j0 : 1; j < jend && j < n - 1; j++) Ml[(j - j0) * s] = d[(j - 1) * BATCH + l];
    if (j0 == 0) Ml[0] = ((h0 + h1) * d[l] - h0 * d[BATCH + l]) / h1;
    if (jend == n) Ml[(n - 1 - j0) * s] = ((hl + hk) * d[(m - 1) * BATCH + l] - hl * d[(m - 2) * BATCH + l]) / hk;
  }
}

/* dst = the second derivatives along axis d of src: both C-order arrays of `total` elements
 * with the plan's strides; along axis d the nodes j0 .. j0+nj-1 of every line are written
 * (dst holds nj nodes along d, src all of them; j0 = 0, nj = n for a whole block). */
static void apply_axis(const ewdls_interp_plan *p, int d, const double *src, double *dst, size_t total, size_t j0,
                       size_t nj, double *scratch) {
  const axis_t *a = &p->ax[d];
  const size_t st = p->stride[d], block = a->n * st;
  if (st == 1) /* the last axis: lines are whole blocks, BATCH of them at a time */
    for (size_t o = 0, oo = 0; o < total; o += BATCH * block, oo += BATCH * nj) {
      const size_t nl = (total - o) / block < BATCH ? (total - o) / block : BATCH;
      axis_second_derivatives_batch(a, src + o, 1, block, nl, dst + oo, nj, j0, nj, scratch);
    }
  else /* lines of the same block are neighbours in memory */
    for (size_t o = 0, oo = 0; o < total; o += block, oo += nj * st)
      for (size_t in = 0; in < st; in += BATCH)
        axis_second_derivatives_batch(a, src + o + in, st, 1, st - in < BATCH ? st - in : BATCH, dst + oo + in, 1, j0,
                                      nj, scratch);
}

static int locate(const ewdls_interp_plan *p, const axis_t *a, double x, size_t *cell, double *uout);
static void window(size_t n, size_t i, size_t width, size_t *j0, size_t *m);

/* The axis-0 nodes row0 .. row0+nrow-1 that the points with x[0] in window[] read: the
 * union, over the cells those points fall in, of the spline's nodes i, i+1, the reference
 * rule's window and the stored-error window (locate_axis); the windows move monotonically
 * with the cell, so the union runs from the lowest cell's to the highest cell's.  window
 * NULL: every node. */
static int window_rows(const ewdls_interp_plan *p, const double *win, size_t *row0, size_t *nrow) {
  const axis_t *a = &p->ax[0];
  *row0 = 0, *nrow = a->n;
  if (!win) return EWDLS_SUCCESS;
  size_t c[2];
  for (int e = 0; e < 2; e++) {
    double u;
    int s = locate(p, a, win[e], &c[e], &u);
    if (s) return s;
  }
  if (!(win[0] <= win[1]))
    return ewdls_status_set(EWDLS_EINVAL, "%s: the window [%.10g, %.10g] of %s is empty", p->quantity, win[0], win[1],
                            a->name);
  if (a->n == 1) return EWDLS_SUCCESS;
  const size_t ilo = c[0] < c[1] ? c[0] : c[1], ihi = c[0] < c[1] ? c[1] : c[0]; /* decreasing axes swap them */
  size_t j, m, j4, m4;
  window(a->n, ilo, EWDLS_INTERP_REF_NODES, &j, &m);
  window(a->n, ilo, 4, &j4, &m4);
  size_t lo = j < j4 ? j : j4;
  if (ilo < lo) lo = ilo;
  window(a->n, ihi, EWDLS_INTERP_REF_NODES, &j, &m);
  window(a->n, ihi, 4, &j4, &m4);
  size_t hi = j + m > j4 + m4 ? j + m : j4 + m4; /* one past the last */
  if (ihi + 2 > hi) hi = ihi + 2;
  *row0 = lo, *nrow = hi - lo;
  return EWDLS_SUCCESS;
}

int ewdls_interp_window_nodes(const ewdls_interp_axis *axis, const double win[2], size_t *first, size_t *count) {
  if (!axis || !win || !first || !count)
    return ewdls_status_set(EWDLS_EINVAL, "interpolation: no axis, window or output");
  ewdls_interp_plan *p = calloc(1, sizeof *p); /* an axis-0 of its own, for locate and its messages */
  if (!p) return ewdls_status_set(EWDLS_ENOMEM, "interpolation: out of memory");
  snprintf(p->quantity, sizeof p->quantity, "interpolation");
  p->rank = 1;
  size_t r0 = 0, nr = 0;
  int s = axis_init(&p->ax[0], axis, 0, p->quantity);
  if (!s) s = window_rows(p, win, &r0, &nr);
  if (!s && p->ax[0].even) { /* internal node k is the caller's |k - (nuser - 1)| */
    const size_t off = p->ax[0].nuser - 1, k0 = r0, k1 = r0 + nr - 1;
    const size_t a = k0 > off ? k0 - off : off - k0, b = k1 > off ? k1 - off : off - k1;
    size_t lo = a < b ? a : b, hi = a < b ? b : a;
    if (k0 <= off && off <= k1) lo = 0;
    r0 = lo, nr = hi - lo + 1;
  }
  if (!s) *first = r0, *count = nr;
  ewdls_interp_plan_free(p);
  return s;
}

static int plan_build(const char *quantity, int rank, const ewdls_interp_axis *axes, const double *values,
                      const double *errors, const double *win, ewdls_interp_plan **plan) {
  *plan = NULL;
  const char *q = (quantity && *quantity) ? quantity : "interpolation";
  if (rank < 1 || rank > EWDLS_INTERP_MAX_RANK)
    return ewdls_status_set(EWDLS_EINVAL, "%s: rank %d outside 1..%d", q, rank, EWDLS_INTERP_MAX_RANK);
  if (!axes || !values) return ewdls_status_set(EWDLS_EINVAL, "%s: no axes or no data", q);
  ewdls_interp_plan *p = calloc(1, sizeof *p);
  if (!p) return ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
  snprintf(p->quantity, sizeof p->quantity, "%s", q);
  p->rank = rank;
  int s = EWDLS_SUCCESS;
  double *scratch = NULL, *full = NULL;
  size_t nmax = 1, N = 1;
  for (int k = 0; k < rank; k++) {
    if ((s = axis_init(&p->ax[k], &axes[k], k, q))) goto fail;
    if (N > ((size_t)-1) / 16 / p->ax[k].n) {
      s = ewdls_status_set(EWDLS_EINVAL, "%s: grid too large", q);
      goto fail;
    }
    N *= p->ax[k].n;
    if (p->ax[k].n > nmax) nmax = p->ax[k].n;
  }
  for (int k = rank; k-- > 0;) p->stride[k] = (k == rank - 1) ? 1 : p->stride[k + 1] * p->ax[k + 1].n;
  if ((s = window_rows(p, win, &p->row0, &p->nrow))) goto fail;
  const int part = p->nrow < p->ax[0].n; /* a window that keeps every node is the whole plan */
  if (part) p->win[0] = win[0], p->win[1] = win[1];
  const size_t s0 = p->stride[0], B = p->nrow * s0, nsub = (size_t)1 << rank, rlo = p->row0, rhi = p->row0 + p->nrow;
  p->ntot = B;
  p->coef = malloc(nsub * B * sizeof *p->coef);
  scratch = malloc(BATCH * nmax * sizeof *scratch);
  /* block 0 on every axis-0 node: the axis-0 solve needs them all (a scratch copy when only
   * some are kept) */
  full = part ? malloc(N * sizeof *full) : p->coef;
  if (!p->coef || !scratch || !full) {
    s = ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
    goto fail;
  }
  if (errors) {
    p->err = malloc(B * sizeof *p->err);
    if (!p->err) {
      s = ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory", q);
      goto fail;
    }
  }
  /* Copy (and mirror along even axes): internal node index -> caller's index, by an odometer
   * over the internal indices (last axis fastest) and the caller's strides; the errors at the
   * kept axis-0 nodes only. */
  size_t ustride[EWDLS_INTERP_MAX_RANK], idx[EWDLS_INTERP_MAX_RANK] = {0};
  for (int k = rank; k-- > 0;) ustride[k] = k == rank - 1 ? 1 : ustride[k + 1] * p->ax[k + 1].nuser;
  for (size_t i = 0; i < N; i++) {
    size_t src = 0;
    const int kept = idx[0] >= rlo && idx[0] < rhi;
    for (int k = 0; k < rank; k++) {
      const axis_t *a = &p->ax[k];
      const size_t j = idx[k];
      src += (a->even ? (j >= a->nuser - 1 ? j - (a->nuser - 1) : (a->nuser - 1) - j) : j) * ustride[k];
    }
    for (int k = rank - 1; k >= 0 && ++idx[k] == p->ax[k].n; k--) idx[k] = 0;
    if (!isfinite(values[src])) {
      s = ewdls_status_set(EWDLS_EINVAL, "%s: data value %zu is not finite", q, src);
      goto fail;
    }
    full[i] = values[src];
    if (errors && kept) {
      if (errors[src] < 0) {
        s = ewdls_status_set(EWDLS_EINVAL, "%s: error value %zu is negative", q, src);
        goto fail;
      }
      p->err[i - rlo * s0] = errors[src]; /* NaN kept: unknown error */
    }
  }
  if (part) memcpy(p->coef, full + rlo * s0, B * sizeof *p->coef);
  /* Block S = second derivatives along every axis in S: apply the 1-D operator along the
   * highest axis d of S to block S minus that axis (computed before).  S = {0} (d = 0) from
   * block 0 on every node, keeping the kept nodes; every other S along an axis d > 0, line by
   * line on the kept nodes alone. */
  for (size_t S = 1; S < nsub; S++) {
    int d = 0;
    for (int k = 0; k < rank; k++)
      if (S & ((size_t)1 << k)) d = k;
    double *dst = p->coef + S * B;
    if (d == 0) apply_axis(p, 0, full, dst, N, rlo, p->nrow, scratch);
    else apply_axis(p, d, p->coef + (S & ~((size_t)1 << d)) * B, dst, B, 0, p->ax[d].n, scratch);
  }
  if (part) free(full);
  free(scratch);
  p->axes_id = axes_fingerprint(p);
  *plan = p;
  return EWDLS_SUCCESS;
fail:
  if (full != p->coef) free(full);
  free(scratch);
  ewdls_interp_plan_free(p);
  return s;
}

int ewdls_interp_plan_alloc(const char *quantity, int rank, const ewdls_interp_axis *axes, const double *values,
                            const double *errors, ewdls_interp_plan **plan) {
  return plan_build(quantity, rank, axes, values, errors, NULL, plan);
}

int ewdls_interp_plan_alloc_window(const char *quantity, int rank, const ewdls_interp_axis *axes,
                                   const double *values, const double *errors, const double win[2],
                                   ewdls_interp_plan **plan) {
  return plan_build(quantity, rank, axes, values, errors, win, plan);
}

/* Locate x on axis a: cell index i (0 <= i <= n-2, or 0 for n = 1) and the mapped
 * coordinate u.  Range errors name the quantity, the axis and its range. */
static int locate(const ewdls_interp_plan *p, const axis_t *a, double x, size_t *cell, double *uout) {
  if (isnan(x)) return ewdls_status_set(EWDLS_EINVAL, "%s: %s is NaN", p->quantity, a->name);
  double slack = RANGE_SLACK * (a->hi - a->lo);
  if (a->n == 1) slack = RANGE_SLACK * fabs(a->lo);
  if (!(x >= a->lo - slack && x <= a->hi + slack)) {
    if (a->n == 1)
      return ewdls_status_set(EWDLS_ERANGE, "%s: %s = %.10g is not the single stored value %.10g (no extrapolation)",
                              p->quantity, a->name, x, a->lo);
    return ewdls_status_set(EWDLS_ERANGE, "%s: %s = %.10g is outside the stored grid [%.10g, %.10g] (no extrapolation)",
                            p->quantity, a->name, x, a->lo, a->hi);
  }
  if (x < a->lo) x = a->lo;
  if (x > a->hi) x = a->hi;
  double u = a->sign * (a->log ? log(x) : x);
  const size_t n = a->n;
  size_t i = 0;
  if (n >= 2) {
    if (u <= a->u[0]) u = a->u[0];
    if (u >= a->u[n - 1]) u = a->u[n - 1];
    /* the last node of u[0 .. n-2] at or below u (u[0] <= u): the cell.  Halving without a
     * branch on the data (a conditional move; a scan's points otherwise cost a mispredicted
     * jump per halving): the candidates base[0 .. len) always hold it, base[0] <= u. */
    const double *base = a->u;
    for (size_t len = n - 1; len > 1;) {
      const size_t half = len / 2;
      base = base[half] <= u ? base + half : base;
      len -= half;
    }
    i = (size_t)(base - a->u);
  }
  *cell = i;
  *uout = u;
  return EWDLS_SUCCESS;
}

int ewdls_interp_check(const ewdls_interp_plan *p, const double *x) {
  if (!p || !x) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan or no point");
  for (int k = 0; k < p->rank; k++) {
    size_t i;
    double u;
    int s = locate(p, &p->ax[k], x[k], &i, &u);
    if (s) return s;
  }
  return EWDLS_SUCCESS;
}

/* Weights of the local Lagrange interpolant through nodes j..j+m-1 at u. */
static void lagrange_weights(const axis_t *a, size_t j, size_t m, double u, double *L) {
  const double *den = a->lden + j * m; /* the window of the reference rule: m = min(n, 6) */
  for (size_t r = 0; r < m; r++) {
    double num = 1.0;
    for (size_t c = 0; c < m; c++)
      if (c != r) num *= u - a->u[j + c];
    L[r] = num / den[r];
  }
}

static void window(size_t n, size_t i, size_t width, size_t *j0, size_t *m) {
  size_t w = n < width ? n : width;
  size_t back = (w - 1) / 2; /* width 6: i-2 .. i+3; width 4: i-1 .. i+2 */
  size_t j = i >= back ? i - back : 0;
  if (j + w > n) j = n - w;
  *j0 = j;
  *m = w;
}

/* A one-dimensional rule along an axis (ewdls_interp_rule): the sum over entries r of
 * wt[r] * (block bit[r] of the coefficients at node[r]).  The spline rule (eq. 1)
 * has 4 entries (values and second derivatives at nodes i, i+1), the Lagrange
 * reference rule (eq. 5) up to EWDLS_INTERP_REF_NODES entries (values only). */
typedef ewdls_interp_rule rule_t;

static void spline_rule(const axis_t *a, size_t i, double u, rule_t *r) {
  if (a->n == 1) {
    r->m = 1, r->node[0] = 0, r->bit[0] = 0, r->wt[0] = 1.0;
    return;
  }
  double h = a->u[i + 1] - a->u[i], t = (u - a->u[i]) / h, t1 = 1.0 - t;
  r->m = 4;
  r->node[0] = i, r->bit[0] = 0, r->wt[0] = t1;
  r->node[1] = i + 1, r->bit[1] = 0, r->wt[1] = t;
  r->node[2] = i, r->bit[2] = 1, r->wt[2] = (t1 * t1 * t1 - t1) * h * h / 6.0;
  r->node[3] = i + 1, r->bit[3] = 1, r->wt[3] = (t * t * t - t) * h * h / 6.0;
}

static void lagrange_rule(const axis_t *a, size_t i, double u, rule_t *r) {
  size_t j, m;
  if (a->n == 1) {
    r->m = 1, r->node[0] = 0, r->bit[0] = 0, r->wt[0] = 1.0;
    return;
  }
  window(a->n, i, EWDLS_INTERP_REF_NODES, &j, &m);
  lagrange_weights(a, j, m, u, r->wt);
  r->m = (int)m;
  for (size_t c = 0; c < m; c++) r->node[c] = j + c, r->bit[c] = 0;
}

/* The tensor product of one rule per axis applied to the plan's coefficients: the sum
 * over the entries, the last axis fastest, of (prod_k wt_k) * coefficient.  Ranks 1 and 2
 * (every table of src/gamma) have their own loops with the same terms in the same order
 * and the same products (1.0 * w0 * w1 = w0 * w1 exactly), so the sum is bitwise that of
 * the general loop. */
static double tensor_sum(const ewdls_interp_plan *p, const rule_t *const *rules) {
  const int R = p->rank;
  if (R == 1) {
    const rule_t *r0 = rules[0];
    const size_t s0 = p->stride[0], N = p->ntot, row0 = p->row0;
    double sum = 0.0;
    for (int a = 0; a < r0->m; a++) sum += r0->wt[a] * p->coef[r0->bit[a] * N + (r0->node[a] - row0) * s0];
    return sum;
  }
  if (R == 2) {
    const rule_t *r0 = rules[0], *r1 = rules[1];
    const size_t s0 = p->stride[0], s1 = p->stride[1], N = p->ntot, row0 = p->row0;
    size_t off1[EWDLS_INTERP_REF_NODES];
    for (int b = 0; b < r1->m; b++) off1[b] = ((size_t)r1->bit[b] << 1) * N + r1->node[b] * s1;
    double sum = 0.0;
    for (int a = 0; a < r0->m; a++) {
      const double w0 = r0->wt[a], *c = p->coef + r0->bit[a] * N + (r0->node[a] - row0) * s0;
      for (int b = 0; b < r1->m; b++) sum += w0 * r1->wt[b] * c[off1[b]];
    }
    return sum;
  }
  int idx[EWDLS_INTERP_MAX_RANK] = {0};
  double sum = 0.0;
  for (;;) {
    size_t off = 0, blk = 0;
    double wt = 1.0;
    for (int k = 0; k < R; k++) {
      const rule_t *r = rules[k];
      off += (r->node[idx[k]] - (k == 0 ? p->row0 : 0)) * p->stride[k];
      blk |= (size_t)r->bit[idx[k]] << k;
      wt *= r->wt[idx[k]];
    }
    sum += wt * p->coef[blk * p->ntot + off];
    int k = R - 1;
    while (k >= 0 && ++idx[k] == rules[k]->m) idx[k--] = 0;
    if (k < 0) break;
  }
  return sum;
}

/* The rank-2 loop of tensor_sum_n for exactly W plans (W accumulators in registers). */
#define TENSOR_SUM_W(W)                                                                                        \
  static void tensor_sum_w##W(const ewdls_interp_plan *const *plans, const rule_t *r0, const rule_t *r1,      \
                              double *sums) {                                                                 \
    const ewdls_interp_plan *p = plans[0];                                                                    \
    const size_t s0 = p->stride[0], s1 = p->stride[1], N = p->ntot, row0 = p->row0;                           \
    size_t off1[EWDLS_INTERP_REF_NODES];                                                                      \
    for (int b = 0; b < r1->m; b++) off1[b] = ((size_t)r1->bit[b] << 1) * N + r1->node[b] * s1;               \
    const double *c[W];                                                                                       \
    double acc[W];                                                                                            \
    for (size_t q = 0; q < (W); q++) c[q] = plans[q]->coef, acc[q] = 0.0;                                     \
    for (int a = 0; a < r0->m; a++) {                                                                         \
      const double w0 = r0->wt[a];                                                                            \
      const size_t base = r0->bit[a] * N + (r0->node[a] - row0) * s0;                                         \
      for (int b = 0; b < r1->m; b++) {                                                                       \
        const double w = w0 * r1->wt[b];                                                                      \
        const size_t off = base + off1[b];                                                                    \
        for (size_t q = 0; q < (W); q++) acc[q] += w * c[q][off];                                             \
      }                                                                                                       \
    }                                                                                                         \
    for (size_t q = 0; q < (W); q++) sums[q] = acc[q];                                                        \
  }
TENSOR_SUM_W(2)
TENSOR_SUM_W(3)
TENSOR_SUM_W(4)
TENSOR_SUM_W(5)
TENSOR_SUM_W(6)
TENSOR_SUM_W(7)
TENSOR_SUM_W(8)
#undef TENSOR_SUM_W
_Static_assert(EWDLS_INTERP_MAX_PLANS == 8, "tensor_sum_n has loops for 2 .. 8 plans");

/* tensor_sum of n plans on the same axes at once: sums[q] is bitwise
 * tensor_sum(plans[q], rules) (the same weight products, the same terms in the same order, one
 * accumulator per plan), the n accumulations interleaved.  Each sum is a chain of dependent
 * additions; interleaving n of them lets the processor overlap them instead of waiting for
 * each addition in turn. */
static void tensor_sum_n(const ewdls_interp_plan *const *plans, size_t n, const rule_t *const *rules, double *sums) {
  int same = 1; /* the loops of tensor_sum_w take plans[0]'s block size and kept nodes for all */
  for (size_t q = 1; q < n; q++) same = same && plans[q]->row0 == plans[0]->row0 && plans[q]->ntot == plans[0]->ntot;
  if (plans[0]->rank == 2 && same)
    switch (n) {
    case 2: tensor_sum_w2(plans, rules[0], rules[1], sums); return;
    case 3: tensor_sum_w3(plans, rules[0], rules[1], sums); return;
    case 4: tensor_sum_w4(plans, rules[0], rules[1], sums); return;
    case 5: tensor_sum_w5(plans, rules[0], rules[1], sums); return;
    case 6: tensor_sum_w6(plans, rules[0], rules[1], sums); return;
    case 7: tensor_sum_w7(plans, rules[0], rules[1], sums); return;
    case 8: tensor_sum_w8(plans, rules[0], rules[1], sums); return;
    default: break;
    }
  for (size_t q = 0; q < n; q++) sums[q] = tensor_sum(plans[q], rules); /* one plan, other ranks */
}

/* Axis k of a point at coordinate x: its rules (the estimate's too if estimate). */
static int locate_axis(const ewdls_interp_plan *p, int k, double x, int estimate, ewdls_interp_point *pt) {
  const axis_t *a = &p->ax[k];
  double u = 0.0;
  size_t i = 0;
  int s = locate(p, a, x, &i, &u);
  if (s) return s;
  pt->x[k] = x;
  spline_rule(a, i, u, &pt->ax[k].sp);
  if (!estimate) return EWDLS_SUCCESS;
  const double uc = a->n == 1 ? u : 0.5 * (a->u[i] + a->u[i + 1]);
  lagrange_rule(a, i, u, &pt->ax[k].lg);
  spline_rule(a, i, uc, &pt->ax[k].spc);
  lagrange_rule(a, i, uc, &pt->ax[k].lgc);
  pt->ax[k].ref = a->n >= 5; /* fewer nodes: the reference equals the spline */
  if (a->n == 1) pt->ax[k].je = 0, pt->ax[k].me = 1;
  else window(a->n, i, 4, &pt->ax[k].je, &pt->ax[k].me);
  return EWDLS_SUCCESS;
}

int ewdls_interp_locate(const ewdls_interp_plan *p, const double *x, int what, ewdls_interp_point *pt) {
  if (!p || !x || !pt) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan, point or output");
  if (what != EWDLS_INTERP_VALUE_ONLY && what != EWDLS_INTERP_WITH_ESTIMATE)
    return ewdls_status_set(EWDLS_EINVAL, "%s: unknown locate mode %d", p->quantity, what);
  pt->rank = p->rank;
  pt->estimate = what == EWDLS_INTERP_WITH_ESTIMATE;
  pt->axes_id = p->axes_id;
  for (int k = 0; k < p->rank; k++) {
    int s = locate_axis(p, k, x[k], pt->estimate, pt);
    if (s) return s;
  }
  return EWDLS_SUCCESS;
}

/* pt was located on p's axes. */
static int same_axes(const ewdls_interp_plan *p, const ewdls_interp_point *pt) {
  if (pt->rank == p->rank && pt->axes_id == p->axes_id) return EWDLS_SUCCESS;
  return ewdls_status_set(EWDLS_EINVAL, "%s: the point was located on other axes", p->quantity);
}

int ewdls_interp_value_at(const ewdls_interp_plan *p, const ewdls_interp_point *pt, double *val) {
  if (!p) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan, point or output");
  return ewdls_interp_value_at_n(&p, 1, pt, val);
}

int ewdls_interp_value_only(const ewdls_interp_plan *p, const double *x, double *val) {
  if (!p || !x || !val) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan, point or output");
  ewdls_interp_point pt;
  int s = ewdls_interp_locate(p, x, EWDLS_INTERP_VALUE_ONLY, &pt);
  return s ? s : ewdls_interp_value_at(p, &pt, val);
}

/* ---- the rank-2 error estimate, collapsed along axis 0 first ----------------------------
 * At rank 2 each sum of eq. (6) is the bilinear form of an axis-0 rule r0 and an axis-1 rule
 * r1; it is computed as sum_b r1.wt[b] G(r0; r1.node[b], r1.bit[b]) with the partial sums
 * along axis 0, G(r0; j, bit) = sum_a r0.wt[a] coef[r0.bit[a] + 2 bit][r0.node[a], j]: the
 * terms of the tensor sum in another association (equal to rounding).  A line
 * (ewdls_interp_line) stores G for every j of its fixed axis-0 point, so that a scan along
 * axis 1 evaluates one-dimensional sums only, and both give the same bits.  The value itself
 * is always the tensor sum. */
enum { G_SP = 0, G_LG, G_SPC, G_LGC, G_N };

static const rule_t *g_rule(const ewdls_interp_point *pt, int X) {
  const rule_t *r[G_N] = {&pt->ax[0].sp, &pt->ax[0].lg, &pt->ax[0].spc, &pt->ax[0].lgc};
  return r[X];
}

static double g0(const ewdls_interp_plan *p, const rule_t *r0, size_t j, unsigned bit1) {
  const size_t N = p->ntot, s0 = p->stride[0], row0 = p->row0;
  const double *c = p->coef + ((size_t)bit1 << 1) * N + j * p->stride[1];
  double acc = 0.0;
  for (int a = 0; a < r0->m; a++) acc += r0->wt[a] * c[r0->bit[a] * N + (r0->node[a] - row0) * s0];
  return acc;
}

struct ewdls_interp_line {
  const ewdls_interp_plan *plan;
  double x0;          /* the fixed axis-0 coordinate */
  size_t n1;          /* axis-1 nodes */
  double *g;          /* G(X; j, bit) at [(X 2 + bit) n1 + j] */
  double *emax;       /* largest stored error over the axis-0 window per j (NaN: one is NaN); NULL: none */
  ewdls_interp_point at; /* axis 0 of the point (rules, window) */
  rule_t *csp, *clg;     /* axis 1: the spline and reference rules at the centre of each cell */
};

/* fmax for the estimate's moduli (the same result; inline: fmax is a library call). */
static inline double max2(double a, double b) { return a >= b || isnan(b) ? a : b; }

/* SAFETY-free estimate of eq. (6) at rank 2, given the value (axes in the order of the general
 * loop: 0, then 1), with G computed at the nodes the rules touch (ewdls_interp_line_eval_n
 * takes G from the line's arrays, the same sums term by term). */
static double estimate2(const ewdls_interp_plan *p, const ewdls_interp_point *pt, double val) {
  double est = 0.0;
  if (pt->ax[0].ref) { /* along axis 0: the axis-0 rules lg, spc, lgc against the spline along axis 1 */
    const rule_t *r1 = &pt->ax[1].sp;
    double lg = 0.0, sc = 0.0, lc = 0.0;
    for (int b = 0; b < r1->m; b++) {
      const double w = r1->wt[b];
      lg += w * g0(p, &pt->ax[0].lg, r1->node[b], r1->bit[b]);
      sc += w * g0(p, &pt->ax[0].spc, r1->node[b], r1->bit[b]);
      lc += w * g0(p, &pt->ax[0].lgc, r1->node[b], r1->bit[b]);
    }
    est += max2(fabs(val - lg), fabs(sc - lc));
  }
  if (pt->ax[1].ref) { /* along axis 1: the spline along axis 0 against the axis-1 rules */
    const rule_t *lg1 = &pt->ax[1].lg, *sc1 = &pt->ax[1].spc, *lc1 = &pt->ax[1].lgc;
    double lg = 0.0, sc = 0.0, lc = 0.0;
    for (int b = 0; b < lg1->m; b++) lg += lg1->wt[b] * g0(p, &pt->ax[0].sp, lg1->node[b], lg1->bit[b]);
    for (int b = 0; b < sc1->m; b++) sc += sc1->wt[b] * g0(p, &pt->ax[0].sp, sc1->node[b], sc1->bit[b]);
    for (int b = 0; b < lc1->m; b++) lc += lc1->wt[b] * g0(p, &pt->ax[0].sp, lc1->node[b], lc1->bit[b]);
    est += max2(fabs(val - lg), fabs(sc - lc));
  }
  return est;
}



/* The stored-error part: the largest stored error on the 4^rank stencil that carries the
 * spline, NaN if one of them is NaN (unknown); at rank 2 from a line's per-column maxima. */
static double stored_error(const ewdls_interp_plan *p, const ewdls_interp_line *l, const ewdls_interp_point *pt) {
  if (!p->err) return 0.0;
  double emax = 0.0;
  int enan = 0;
  if (l) {
    for (size_t j = pt->ax[1].je; j < pt->ax[1].je + pt->ax[1].me; j++) {
      const double e = l->emax[j];
      if (isnan(e)) enan = 1;
      else if (e > emax) emax = e;
    }
    return enan ? NAN : emax;
  }
  const int R = pt->rank;
  size_t idx[EWDLS_INTERP_MAX_RANK] = {0};
  for (;;) {
    size_t off = 0;
    for (int k = 0; k < R; k++) off += (pt->ax[k].je + idx[k] - (k == 0 ? p->row0 : 0)) * p->stride[k];
    const double e = p->err[off];
    if (isnan(e)) enan = 1;
    else if (e > emax) emax = e;
    int k = R - 1;
    while (k >= 0 && ++idx[k] == pt->ax[k].me) idx[k--] = 0;
    if (k < 0) break;
  }
  return enan ? NAN : emax;
}

/* The nodes of rule r lie in [lo, hi). */
static int rule_within(const rule_t *r, size_t lo, size_t hi) {
  for (int b = 0; b < r->m; b++)
    if (r->node[b] < lo || r->node[b] >= hi) return 0;
  return 1;
}

/* The point's axis-0 rules read only the nodes the plan kept (ewdls_interp_plan_alloc_window). */
static int within_window(const ewdls_interp_plan *p, const ewdls_interp_point *pt) {
  if (p->nrow == p->ax[0].n) return EWDLS_SUCCESS; /* the whole plan */
  const size_t lo = p->row0, hi = p->row0 + p->nrow;
  int ok = rule_within(&pt->ax[0].sp, lo, hi);
  if (ok && pt->estimate)
    ok = rule_within(&pt->ax[0].lg, lo, hi) && rule_within(&pt->ax[0].spc, lo, hi) &&
         rule_within(&pt->ax[0].lgc, lo, hi) && pt->ax[0].je >= lo && pt->ax[0].je + pt->ax[0].me <= hi;
  if (ok) return EWDLS_SUCCESS;
  return ewdls_status_set(EWDLS_ERANGE, "%s: %s = %.10g is outside the window [%.10g, %.10g] the plan was built for",
                          p->quantity, p->ax[0].name, pt->x[0], p->win[0], p->win[1]);
}

/* The arguments of the _at_n evaluations: plans, point and output present, at most
 * EWDLS_INTERP_MAX_PLANS plans, each on the point's axes and, if built for a window, with the
 * point inside it. */
static int check_plans(const ewdls_interp_plan *const *plans, size_t n, const ewdls_interp_point *pt,
                       const void *out) {
  if (!plans || !pt || !out || n > EWDLS_INTERP_MAX_PLANS)
    return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plans, point or output, or more than %d plans",
                            EWDLS_INTERP_MAX_PLANS);
  for (size_t q = 0; q < n; q++) {
    if (!plans[q]) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan");
    int s = same_axes(plans[q], pt);
    if (!s) s = within_window(plans[q], pt);
    if (s) return s;
  }
  return EWDLS_SUCCESS;
}

int ewdls_interp_eval_at_n(const ewdls_interp_plan *const *plans, size_t n, const ewdls_interp_point *pt,
                           ewdls_interp_value *out) {
  int s = check_plans(plans, n, pt, out);
  if (s) return s;
  if (!n) return EWDLS_SUCCESS;
  if (!pt->estimate)
    return ewdls_status_set(EWDLS_EINVAL, "%s: the point was located without the error estimate's rules",
                            plans[0]->quantity);
  const int R = pt->rank;
  const rule_t *rules[EWDLS_INTERP_MAX_RANK] = {0};
  for (int k = 0; k < R; k++) rules[k] = &pt->ax[k].sp;
  double val[EWDLS_INTERP_MAX_PLANS], est[EWDLS_INTERP_MAX_PLANS] = {0}, lg[EWDLS_INTERP_MAX_PLANS],
      sc[EWDLS_INTERP_MAX_PLANS], lc[EWDLS_INTERP_MAX_PLANS];
  tensor_sum_n(plans, n, rules, val);
  /* eq. (6): per axis k, the spline minus the reference that interpolates along k
   * with the 6-node Lagrange rule (spline along the other axes), here and with
   * x_k moved to the centre of its cell, where the error of a resolved cell
   * peaks (so the estimate does not vanish at the nodes); summed over the axes.
   * Rank 2: collapsed along axis 0 first (estimate2). */
  for (int k = 0; k < R && R != 2; k++) {
    if (!pt->ax[k].ref) continue; /* the reference equals the spline */
    rules[k] = &pt->ax[k].lg;
    tensor_sum_n(plans, n, rules, lg);
    rules[k] = &pt->ax[k].spc;
    tensor_sum_n(plans, n, rules, sc);
    rules[k] = &pt->ax[k].lgc;
    tensor_sum_n(plans, n, rules, lc);
    rules[k] = &pt->ax[k].sp;
    for (size_t q = 0; q < n; q++) est[q] += fmax(fabs(val[q] - lg[q]), fabs(sc[q] - lc[q]));
  }
  for (size_t q = 0; q < n; q++) {
    if (R == 2) est[q] = estimate2(plans[q], pt, val[q]);
    out[q].val = val[q];
    out[q].err_data = stored_error(plans[q], NULL, pt);
    out[q].err_interp = EWDLS_INTERP_SAFETY * est[q];
  }
  return EWDLS_SUCCESS;
}

/* ---- lines --------------------------------------------------------------------------- */

void ewdls_interp_line_free(ewdls_interp_line *l) {
  if (!l) return;
  free(l->g);
  free(l->emax);
  free(l->csp);
  free(l->clg);
  free(l);
}

int ewdls_interp_line_alloc(const ewdls_interp_plan *p, double x0, ewdls_interp_line **line) {
  if (!line) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no output for the line");
  *line = NULL;
  if (!p || p->rank != 2) return ewdls_status_set(EWDLS_EINVAL, "interpolation: a line needs a rank-2 plan");
  ewdls_interp_line *l = calloc(1, sizeof *l);
  if (!l) return ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory for a line", p->quantity);
  l->plan = p, l->x0 = x0, l->n1 = p->ax[1].n;
  int s = locate_axis(p, 0, x0, 1, &l->at);
  l->at.rank = 2, l->at.estimate = 1;
  if (!s) s = within_window(p, &l->at); /* every point of the line has these axis-0 rules */
  const size_t n1 = l->n1;
  const size_t ncell = n1 > 1 ? n1 - 1 : 1;
  if (!s && (!(l->g = malloc(G_N * 2 * n1 * sizeof *l->g)) || (p->err && !(l->emax = malloc(n1 * sizeof *l->emax))) ||
             !(l->csp = malloc(ncell * sizeof *l->csp)) || !(l->clg = malloc(ncell * sizeof *l->clg))))
    s = ewdls_status_set(EWDLS_ENOMEM, "%s: out of memory for a line", p->quantity);
  for (size_t i = 0; !s && n1 > 1 && i < ncell; i++) { /* as locate_axis computes them for a point in cell i */
    const axis_t *a = &p->ax[1];
    const double uc = 0.5 * (a->u[i] + a->u[i + 1]);
    spline_rule(a, i, uc, &l->csp[i]);
    lagrange_rule(a, i, uc, &l->clg[i]);
  }
  if (s) {
    ewdls_interp_line_free(l);
    return s;
  }
  for (int X = 0; X < G_N; X++)
    for (unsigned bit = 0; bit < 2; bit++)
      for (size_t j = 0; j < n1; j++) l->g[((size_t)X * 2 + bit) * n1 + j] = g0(p, g_rule(&l->at, X), j, bit);
  for (size_t j = 0; l->emax && j < n1; j++) {
    double emax = 0.0;
    int enan = 0;
    for (size_t i = l->at.ax[0].je; i < l->at.ax[0].je + l->at.ax[0].me; i++) {
      const double e = p->err[(i - p->row0) * p->stride[0] + j * p->stride[1]];
      if (isnan(e)) enan = 1;
      else if (e > emax) emax = e;
    }
    l->emax[j] = enan ? NAN : emax;
  }
  *line = l;
  return EWDLS_SUCCESS;
}

int ewdls_interp_line_locate(const ewdls_interp_line *l, const double *x, ewdls_interp_point *pt) {
  if (!l || !x || !pt) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no line, point or output");
  const ewdls_interp_plan *p = l->plan;
  if (x[0] != l->x0)
    return ewdls_status_set(EWDLS_EINVAL, "%s: the point (%s = %.10g) is not on the line %s = %.10g", p->quantity,
                            p->ax[0].name, x[0], p->ax[0].name, l->x0);
  pt->rank = 2, pt->estimate = 1, pt->axes_id = p->axes_id;
  pt->x[0] = l->x0, pt->ax[0] = l->at.ax[0]; /* what locate_axis gives at x0 */
  const axis_t *a = &p->ax[1];
  if (a->n == 1) return locate_axis(p, 1, x[1], 1, pt);
  /* locate_axis along axis 1, with the cell-centre rules taken from the line */
  double u = 0.0;
  size_t i = 0;
  int s = locate(p, a, x[1], &i, &u);
  if (s) return s;
  pt->x[1] = x[1];
  spline_rule(a, i, u, &pt->ax[1].sp);
  lagrange_rule(a, i, u, &pt->ax[1].lg);
  pt->ax[1].spc = l->csp[i], pt->ax[1].lgc = l->clg[i];
  pt->ax[1].ref = a->n >= 5;
  window(a->n, i, 4, &pt->ax[1].je, &pt->ax[1].me);
  return EWDLS_SUCCESS;
}

int ewdls_interp_line_eval_n(const ewdls_interp_line *const *lines, size_t n, const ewdls_interp_point *pt,
                             ewdls_interp_value *out) {
  if (!lines || !pt || !out || n > EWDLS_INTERP_MAX_PLANS)
    return ewdls_status_set(EWDLS_EINVAL, "interpolation: no lines, point or output, or more than %d lines",
                            EWDLS_INTERP_MAX_PLANS);
  const ewdls_interp_plan *plans[EWDLS_INTERP_MAX_PLANS];
  for (size_t q = 0; q < n; q++) {
    if (!lines[q]) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no line");
    const ewdls_interp_plan *p = plans[q] = lines[q]->plan;
    int s = same_axes(p, pt);
    if (s) return s;
    if (!pt->estimate)
      return ewdls_status_set(EWDLS_EINVAL, "%s: the point was located without the error estimate's rules", p->quantity);
    if (pt->x[0] != lines[q]->x0)
      return ewdls_status_set(EWDLS_EINVAL, "%s: the point (%s = %.10g) is not on the line %s = %.10g", p->quantity,
                              p->ax[0].name, pt->x[0], p->ax[0].name, lines[q]->x0);
  }
  if (!n) return EWDLS_SUCCESS;
  const rule_t *rules[2] = {&pt->ax[0].sp, &pt->ax[1].sp};
  double val[EWDLS_INTERP_MAX_PLANS];
  tensor_sum_n(plans, n, rules, val);
  /* estimate2 with the lines' arrays: the offsets of G(X; j, bit) are the same for every line
   * (one n1), so they are computed once; the sums are estimate2's, term by term. */
  const size_t n1 = lines[0]->n1;
  const rule_t *r1 = &pt->ax[1].sp, *lg1 = &pt->ax[1].lg, *sc1 = &pt->ax[1].spc, *lc1 = &pt->ax[1].lgc;
  size_t o_sp[EWDLS_INTERP_POINT_NODES], o_lg[EWDLS_INTERP_POINT_NODES], o_sc[EWDLS_INTERP_POINT_NODES],
      o_lc[EWDLS_INTERP_POINT_NODES];
  for (int b = 0; b < r1->m; b++) o_sp[b] = (size_t)r1->bit[b] * n1 + r1->node[b];
  for (int b = 0; b < lg1->m; b++) o_lg[b] = (size_t)(G_SP * 2 + lg1->bit[b]) * n1 + lg1->node[b];
  for (int b = 0; b < sc1->m; b++) o_sc[b] = (size_t)(G_SP * 2 + sc1->bit[b]) * n1 + sc1->node[b];
  for (int b = 0; b < lc1->m; b++) o_lc[b] = (size_t)(G_SP * 2 + lc1->bit[b]) * n1 + lc1->node[b];
  const int ref0 = pt->ax[0].ref, ref1 = pt->ax[1].ref;
  for (size_t q = 0; q < n; q++) {
    const double *g = lines[q]->g, v = val[q];
    if (lines[q]->n1 != n1) return ewdls_status_set(EWDLS_EINVAL, "interpolation: lines of other axes");
    double est = 0.0;
    if (ref0) {
      const double *glg = g + (size_t)G_LG * 2 * n1, *gsc = g + (size_t)G_SPC * 2 * n1, *glc = g + (size_t)G_LGC * 2 * n1;
      double lg = 0.0, sc = 0.0, lc = 0.0;
      for (int b = 0; b < r1->m; b++) {
        const double w = r1->wt[b];
        lg += w * glg[o_sp[b]];
        sc += w * gsc[o_sp[b]];
        lc += w * glc[o_sp[b]];
      }
      est += max2(fabs(v - lg), fabs(sc - lc));
    }
    if (ref1) {
      double lg = 0.0, sc = 0.0, lc = 0.0;
      for (int b = 0; b < lg1->m; b++) lg += lg1->wt[b] * g[o_lg[b]];
      for (int b = 0; b < sc1->m; b++) sc += sc1->wt[b] * g[o_sc[b]];
      for (int b = 0; b < lc1->m; b++) lc += lc1->wt[b] * g[o_lc[b]];
      est += max2(fabs(v - lg), fabs(sc - lc));
    }
    out[q].val = v;
    out[q].err_data = stored_error(plans[q], lines[q], pt);
    out[q].err_interp = EWDLS_INTERP_SAFETY * est;
  }
  return EWDLS_SUCCESS;
}

int ewdls_interp_eval_at(const ewdls_interp_plan *p, const ewdls_interp_point *pt, ewdls_interp_value *out) {
  if (!p) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan, point or output");
  return ewdls_interp_eval_at_n(&p, 1, pt, out);
}

int ewdls_interp_value_at_n(const ewdls_interp_plan *const *plans, size_t n, const ewdls_interp_point *pt,
                            double *val) {
  int s = check_plans(plans, n, pt, val);
  if (s) return s;
  if (!n) return EWDLS_SUCCESS;
  const rule_t *rules[EWDLS_INTERP_MAX_RANK] = {0};
  for (int k = 0; k < pt->rank; k++) rules[k] = &pt->ax[k].sp;
  tensor_sum_n(plans, n, rules, val);
  return EWDLS_SUCCESS;
}

int ewdls_interp_eval(const ewdls_interp_plan *p, const double *x, ewdls_interp_value *out) {
  if (!p || !x || !out) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no plan, point or output");
  ewdls_interp_point pt;
  int s = ewdls_interp_locate(p, x, EWDLS_INTERP_WITH_ESTIMATE, &pt);
  return s ? s : ewdls_interp_eval_at(p, &pt, out);
}

int ewdls_interp_eval_result(const ewdls_interp_plan *p, const double *x, ewdls_result *r) {
  ewdls_interp_value v;
  int s = ewdls_interp_eval(p, x, &v);
  if (s) return s;
  r->val = v.val;
  r->err = v.err_data + v.err_interp;
  return EWDLS_SUCCESS;
}

int ewdls_interp_rank(const ewdls_interp_plan *p) { return p ? p->rank : 0; }

int ewdls_interp_axis_info(const ewdls_interp_plan *p, int k, size_t *n, double *lo, double *hi) {
  if (!p || k < 0 || k >= p->rank) return ewdls_status_set(EWDLS_EINVAL, "interpolation: no axis %d", k);
  if (n) *n = p->ax[k].nuser;
  if (lo) *lo = p->ax[k].lo;
  if (hi) *hi = p->ax[k].hi;
  return EWDLS_SUCCESS;
}

int ewdls_interp_plan_from_db(const ewdls_db *db, const char *path, const ewdls_interp_scale *scales,
                              ewdls_interp_plan **plan) {
  *plan = NULL;
  double *data = NULL, *err = NULL, *ax[EWDLS_INTERP_MAX_RANK] = {0};
  char **axes = NULL;
  size_t naxes = 0, dims[EWDLS_DB_MAX_RANK], edims[EWDLS_DB_MAX_RANK];
  int rank = 0, erank = 0, s;
  if ((s = ewdls_db_read(db, path, &data, dims, &rank))) goto done;
  if (rank > EWDLS_INTERP_MAX_RANK) {
    s = ewdls_status_set(EWDLS_EFORMAT, "%s: rank %d above %d", path, rank, EWDLS_INTERP_MAX_RANK);
    goto done;
  }
  if ((s = ewdls_db_axes(db, path, &axes, &naxes))) goto done;
  if (naxes != (size_t)rank) {
    s = ewdls_status_set(EWDLS_EFORMAT, "%s: %zu axes for rank %d", path, naxes, rank);
    goto done;
  }
  ewdls_interp_axis ia[EWDLS_INTERP_MAX_RANK];
  for (int k = 0; k < rank; k++) {
    size_t adims[EWDLS_DB_MAX_RANK];
    int arank = 0;
    if ((s = ewdls_db_read(db, axes[k], &ax[k], adims, &arank))) goto done;
    if (arank != 1 || adims[0] != dims[k]) {
      s = ewdls_status_set(EWDLS_EFORMAT, "%s: axis %s does not match dimension %d", path, axes[k], k);
      goto done;
    }
    const char *slash = strrchr(axes[k], '/');
    ia[k].name = slash ? slash + 1 : axes[k];
    ia[k].n = dims[k];
    ia[k].x = ax[k];
    ia[k].scale = scales ? scales[k] : EWDLS_INTERP_LINEAR;
  }
  char epath[512];
  snprintf(epath, sizeof epath, "%s_err", path);
  if (ewdls_db_has(db, epath)) {
    if ((s = ewdls_db_read(db, epath, &err, edims, &erank))) goto done;
    int same = erank == rank;
    for (int k = 0; same && k < rank; k++) same = edims[k] == dims[k];
    if (!same) {
      s = ewdls_status_set(EWDLS_EFORMAT, "%s: error data set has another shape", path);
      goto done;
    }
  }
  const char *slash = strrchr(path, '/');
  s = ewdls_interp_plan_alloc(slash ? slash + 1 : path, rank, ia, data, err, plan);
done:
  for (int k = 0; k < EWDLS_INTERP_MAX_RANK; k++) free(ax[k]);
  ewdls_db_strings_free(axes, naxes);
  free(data);
  free(err);
  return s;
}
