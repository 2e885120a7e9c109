/* ewdls_interp.h: tensor-product cubic-spline interpolation on rectilinear grids.
 *
 * A plan is built once per stored table (FFTW style: plan once, execute many
 * times).  Building it solves, along every axis, the not-a-knot cubic-spline system
 * for the nodal second derivatives, and stores for every node the 2^rank mixed
 * second-derivative arrays d^{2|S|} f / prod_{k in S} du_k^2 (S a subset of the
 * axes).  Evaluating the tensor-product spline at a point is then a sum of 4^rank
 * products (2^rank cell corners x 2^rank derivative arrays), independent of the
 * grid size apart from a binary search per axis; the error estimate adds a sum of
 * 6^rank products (216 for rank 3, well under a microsecond).  Derivation, error estimate and
 * the measured accuracy on the shipped tables: docs/interpolation.md.
 *
 * Scheme (per axis, in the mapped coordinate u = x or u = ln x):
 *   s(u) = (1-t) y_i + t y_{i+1} + h^2/6 [((1-t)^3-(1-t)) M_i + (t^3-t) M_{i+1}],
 *   t = (u - u_i)/h, h = u_{i+1} - u_i, M the spline's second derivatives with
 *   not-a-knot end conditions (s''' continuous at the second and the last-but-one
 *   node).  Exact for cubic polynomials in u along each axis (n >= 4 nodes); error
 *   O(h^4) for smooth data, including the end cells.  Axes with 3 nodes use the
 *   parabola through them, 2 nodes the straight line, 1 node a constant (the query
 *   must then sit on the node).
 *
 * Error estimate: err_interp = 2 |s(x) - p(x)|, p the tensor-product local
 * Lagrange interpolant of degree 5 through the 6^rank nodes around the cell (error
 * O(h^6)).  Where the data are resolved, p is much closer to the function than s,
 * so s - p tracks the spline's own error point by point; the factor 2 keeps the
 * estimate above it as long as p's error is below half of s's.  It is an
 * estimate, not a bound: where the grid does not resolve the function both
 * interpolants fail (docs/interpolation.md §3 has the measured coverage).  Axes
 * with fewer than 6 nodes use all their nodes (fewer than 5: the estimate along
 * them is zero).  err_data is the largest stored error on the 4^rank nodes around
 * the cell (NaN if any of them is NaN, i.e. unknown).
 *
 * Domain: no extrapolation.  A coordinate outside [min, max] of its axis (a
 * relative slack of 1e-12 of the axis span absorbs rounding of the stored nodes) is
 * refused with EWDLS_ERANGE and a message naming the quantity, the axis and its
 * range; NaN coordinates with EWDLS_EINVAL.
 *
 * Axes: strictly monotonic (increasing or decreasing), finite, not necessarily
 * uniform; EWDLS_INTERP_LOG axes need positive nodes and queries.  Data must be
 * finite.  Ranks 1 .. EWDLS_INTERP_MAX_RANK, data in C order (first axis slowest).
 *
 * Thread safety: a plan is read-only after ewdls_interp_plan_alloc; any number of
 * threads may evaluate the same plan concurrently.  No static mutable state.
 */
#ifndef EWDLS_INTERP_H
#define EWDLS_INTERP_H

#include <stddef.h>

#include "ewdls_db.h"
#include "ewdls_status.h"

#define EWDLS_INTERP_MAX_RANK 4

/* Coordinate in which an axis is interpolated. */
typedef enum {
  EWDLS_INTERP_LINEAR = 0, /* u = x */
  EWDLS_INTERP_LOG = 1,    /* u = ln x (x > 0), e.g. kappa d on its log grid */
  EWDLS_INTERP_EVEN = 2    /* u = x for data even in x, stored for x >= 0 from x_0 = 0
                            * (e.g. S2_dist in Q_perp d): the plan mirrors the data to
                            * -x, so x = 0 is an interior node (no end condition
                            * there) and queries in [-max, max] are accepted */
} ewdls_interp_scale;

typedef struct {
  const char *name;         /* axis name for messages ("kd"); copied (NULL: "axis<k>") */
  size_t n;                 /* number of nodes, >= 1 */
  const double *x;          /* nodes, strictly monotonic; copied */
  ewdls_interp_scale scale;
} ewdls_interp_axis;

typedef struct ewdls_interp_plan ewdls_interp_plan;

/* The interpolated value and its two error contributions (units of the data). */
typedef struct {
  double val;        /* tensor-product not-a-knot cubic spline */
  double err_data;   /* max stored error on the 4^rank stencil (0 without errors) */
  double err_interp; /* 2 |spline - local quintic Lagrange|, see above */
} ewdls_interp_value;

/* Build a plan for data values[] (C order, dims axes[k].n) with optional absolute
 * errors[] of the same shape (NULL: none).  quantity names the table in messages
 * (may be NULL).  Values and nodes are copied: the caller's arrays may be freed.
 * EWDLS_EINVAL: bad rank, axis, non-finite data, negative error; EWDLS_ENOMEM. */
int ewdls_interp_plan_alloc(const char *quantity, int rank, const ewdls_interp_axis *axes,
                            const double *values, const double *errors, ewdls_interp_plan **plan);

/* ---- a plan restricted to a window of axis 0 ------------------------------------------
 * A scan at one or a few values of x[0] (the /h2 tables of src/gamma at one Q_perp) reads a
 * handful of the plan's axis-0 nodes, yet ewdls_interp_plan_alloc solves and stores the
 * second derivatives of every node.  ewdls_interp_plan_alloc_window builds the plan for the
 * points with x[0] in [window[0], window[1]] only: it keeps the axis-0 nodes their rules
 * (spline, reference, stored-error window) touch, solves along axis 0 on the whole data as
 * always, but along the other axes only on the kept nodes (the same operations on each line:
 * every result is bitwise that of the plan of ewdls_interp_plan_alloc).  The window's ends are
 * located as points are (refused alike: outside the grid EWDLS_ERANGE, NaN EWDLS_EINVAL;
 * window[0] <= window[1] or EWDLS_EINVAL).  errors[] is read only at the kept nodes,
 * ewdls_interp_window_nodes below; values[] everywhere.  A point whose axis-0 rules leave the
 * kept nodes is refused with EWDLS_ERANGE naming the window (ewdls_interp_eval_at_n,
 * _value_at_n, line_alloc; a line's points share its axis-0 rules).  window NULL: the whole
 * plan (ewdls_interp_plan_alloc). */
int ewdls_interp_plan_alloc_window(const char *quantity, int rank, const ewdls_interp_axis *axes,
                                   const double *values, const double *errors, const double window[2],
                                   ewdls_interp_plan **plan);

/* The nodes of axis (indices into axis->x as given, first .. first+count-1; for an
 * EWDLS_INTERP_EVEN axis the stored non-negative nodes) at which a plan with this axis as
 * axis 0 and this window reads errors[]: what a caller must fill.  Same refusals as
 * ewdls_interp_plan_alloc_window. */
int ewdls_interp_window_nodes(const ewdls_interp_axis *axis, const double window[2], size_t *first, size_t *count);

/* Read data set `path` of a database with its axes (attribute "axes") and, if it
 * exists, its error data set path + "_err", and build the plan.  scales[k] is the
 * scale of axis k (NULL: all linear).  Axis names are the last path components of
 * the axis data sets.  Errors of the db layer are passed on (EWDLS_EINVAL: no such
 * data set; EWDLS_EFORMAT: inconsistent axes); rank above EWDLS_INTERP_MAX_RANK ->
 * EWDLS_EFORMAT. */
int ewdls_interp_plan_from_db(const ewdls_db *db, const char *path, const ewdls_interp_scale *scales,
                              ewdls_interp_plan **plan);

/* NULL is allowed. */
void ewdls_interp_plan_free(ewdls_interp_plan *plan);

/* Evaluate at x[0..rank).  EWDLS_ERANGE outside the grid, EWDLS_EINVAL for NaN. */
int ewdls_interp_eval(const ewdls_interp_plan *plan, const double *x, ewdls_interp_value *out);

/* The spline value alone (4^rank products; no error estimate), for inner loops
 * such as root bracketing.  Same refusals as ewdls_interp_eval. */
int ewdls_interp_value_only(const ewdls_interp_plan *plan, const double *x, double *val);

/* Same, as a result pair with err = err_data + err_interp. */
int ewdls_interp_eval_result(const ewdls_interp_plan *plan, const double *x, ewdls_result *r);

/* ---- a point located once, evaluated on several plans ------------------------------
 * Tables of several quantities on one grid (the five /h2 quantities of src/gamma) share
 * the search for the cell and the weights of the spline and of the error estimate's
 * Lagrange rules: ewdls_interp_locate computes them once for a point, and
 * ewdls_interp_eval_at / ewdls_interp_value_at apply them to any plan built on the same
 * axes (same node counts, nodes, directions and log scales: an EVEN axis equals the linear
 * axis of its mirrored nodes; checked by a fingerprint of the axes taken at plan_alloc,
 * EWDLS_EINVAL otherwise).  The results are bitwise those of
 * ewdls_interp_eval / ewdls_interp_value_only at the same point (which are these two
 * steps).  Fields are internal (filled by ewdls_interp_locate); a point is a plain value
 * (stack-allocatable, about 2 kB at rank 4) and may be copied. */
#define EWDLS_INTERP_POINT_NODES 6 /* the widest one-dimensional rule: the 6-node reference */
typedef struct {
  int m;                                     /* entries */
  size_t node[EWDLS_INTERP_POINT_NODES];     /* node index along the axis */
  unsigned bit[EWDLS_INTERP_POINT_NODES];    /* 1: the second-derivative block along the axis */
  double wt[EWDLS_INTERP_POINT_NODES];       /* weight */
} ewdls_interp_rule;
typedef struct {
  int rank;
  int estimate;               /* 1: the error estimate's rules were computed too */
  unsigned long long axes_id; /* fingerprint of the axes it was located on */
  double x[EWDLS_INTERP_MAX_RANK]; /* the coordinates */
  struct {
    int ref;                  /* the axis has >= 5 nodes: the reference differs from the spline */
    size_t je, me;            /* stored-error window: nodes je .. je+me-1 */
    ewdls_interp_rule sp, lg, spc, lgc; /* spline and reference at x and at the cell centre */
  } ax[EWDLS_INTERP_MAX_RANK];
} ewdls_interp_point;

/* What ewdls_interp_locate prepares. */
#define EWDLS_INTERP_VALUE_ONLY 0    /* the spline's rule alone (ewdls_interp_value_at) */
#define EWDLS_INTERP_WITH_ESTIMATE 1 /* and the error estimate's (ewdls_interp_eval_at too) */

/* Locate x[0..rank) on plan's axes (same refusals and messages as ewdls_interp_eval,
 * naming plan's quantity) into *pt, with the rules `what` asks for. */
int ewdls_interp_locate(const ewdls_interp_plan *plan, const double *x, int what, ewdls_interp_point *pt);
/* ewdls_interp_eval at a located point (needs EWDLS_INTERP_WITH_ESTIMATE). */
int ewdls_interp_eval_at(const ewdls_interp_plan *plan, const ewdls_interp_point *pt, ewdls_interp_value *out);
/* ewdls_interp_value_only at a located point. */
int ewdls_interp_value_at(const ewdls_interp_plan *plan, const ewdls_interp_point *pt, double *val);

/* The same for n <= EWDLS_INTERP_MAX_PLANS plans on the point's axes at once: out[q] (val[q])
 * is bitwise ewdls_interp_eval_at (ewdls_interp_value_at) of plans[q]; the plans' sums are
 * interleaved, which at rank 2 takes about the time of one or two (each sum is a chain of
 * dependent additions the processor can overlap with the others).  EWDLS_EINVAL for a NULL
 * plan, one of other axes, or n above the limit. */
#define EWDLS_INTERP_MAX_PLANS 8
int ewdls_interp_eval_at_n(const ewdls_interp_plan *const *plans, size_t n, const ewdls_interp_point *pt,
                           ewdls_interp_value *out);
int ewdls_interp_value_at_n(const ewdls_interp_plan *const *plans, size_t n, const ewdls_interp_point *pt,
                            double *val);

/* ---- a rank-2 plan along a line x[0] = x0 (a scan along axis 1) ----------------------
 * The error estimate of a rank-2 plan is computed from partial sums along axis 0 at the
 * axis-1 nodes the point's rules touch (the terms of the tensor sums of eq. 6 in that
 * association; docs/interpolation.md §3).  A line holds those partial sums at every axis-1
 * node for one x0, built once (about 8 n1 short sums), so that every point of a scan
 * along axis 1 at x0 needs one-dimensional sums only (a third of the work of
 * ewdls_interp_eval_at); the results are bitwise those of ewdls_interp_eval_at on the
 * plan.  The line keeps a pointer to its plan: free the line first.  Read-only after
 * alloc (threads may share it). */
typedef struct ewdls_interp_line ewdls_interp_line;
/* EWDLS_EINVAL: plan NULL or not rank 2; x0 outside axis 0: EWDLS_ERANGE as ewdls_interp_eval. */
int ewdls_interp_line_alloc(const ewdls_interp_plan *plan, double x0, ewdls_interp_line **line);
void ewdls_interp_line_free(ewdls_interp_line *line); /* NULL allowed */
/* n <= EWDLS_INTERP_MAX_PLANS lines (of plans on the same axes) at a point located on those
 * axes with x[0] = x0 of every line (EWDLS_INTERP_WITH_ESTIMATE): out[q] bitwise
 * ewdls_interp_eval_at of lines[q]'s plan.  EWDLS_EINVAL for a point off a line or of
 * other axes. */
int ewdls_interp_line_eval_n(const ewdls_interp_line *const *lines, size_t n, const ewdls_interp_point *pt,
                             ewdls_interp_value *out);
/* ewdls_interp_locate(plan of line, x, EWDLS_INTERP_WITH_ESTIMATE, pt) for x[0] = x0 of the
 * line (EWDLS_EINVAL otherwise), the same point, with the axis-0 part copied from the line
 * instead of computed again. */
int ewdls_interp_line_locate(const ewdls_interp_line *line, const double *x, ewdls_interp_point *pt);

/* Range check alone (same rules and messages as ewdls_interp_eval). */
int ewdls_interp_check(const ewdls_interp_plan *plan, const double *x);

/* Rank; number of nodes as given, and the accepted query range [lo, hi] of axis
 * k (for an EWDLS_INTERP_EVEN axis lo = -hi).  NULL pointers allowed.
 * EWDLS_EINVAL for a bad axis index. */
int ewdls_interp_rank(const ewdls_interp_plan *plan);
int ewdls_interp_axis_info(const ewdls_interp_plan *plan, int k, size_t *n, double *lo, double *hi);

#endif
