/* test_interp_window.c: plans restricted to a window of axis 0
 * (ewdls_interp_plan_alloc_window, ewdls_interp_window_nodes; src/interp/ewdls_interp.h).
 *
 * References (a second method for each claim):
 *   - the plan of the whole grid (ewdls_interp_plan_alloc) at every point of the window:
 *     value, stored-error part and estimate equal to the bit (the windowed plan runs the same
 *     operations on each line it keeps), through ewdls_interp_eval, _value_only, _eval_at_n
 *     and lines, ranks 1, 2 and 3, linear, log, even and decreasing axis 0, windows of one
 *     point (on a node, inside a cell, at the ends) and of ranges;
 *   - ewdls_interp_window_nodes as the nodes the plan reads errors[] at: the errors outside
 *     them are made NaN and negative (either would show: a NaN in err_data, a refusal of a
 *     negative error), and the results must still equal the full plan's with sane errors;
 *     for a one-point window at most 6 nodes (the reference rule's width, ewdls_interp.h);
 *   - refusals: a point outside the window and a line outside it (EWDLS_ERANGE naming the
 *     window), an empty or NaN window (EWDLS_EINVAL), a window outside the grid (EWDLS_ERANGE).
 * Every comparison of results is exact (==): the claim is bitwise identity.
 */
#include "ewdls_interp.h"
#include "ewdls_test.h"

#include <math.h>
#include <string.h>

static double f3(double x, double y, double z) {
  return sin(1.3 * x + 0.4) * exp(0.3 * y) + 0.1 * x * y * y + 0.05 * z * x;
}

static int equal(const ewdls_interp_value *a, const ewdls_interp_value *b) {
  return a->val == b->val && a->err_data == b->err_data && a->err_interp == b->err_interp;
}

/* Axis 0 of each case: nodes and scale (decreasing: the nodes in descending order). */
typedef struct {
  const char *what;
  ewdls_interp_scale scale;
  int decreasing;
} axis_case;

/* n nodes on [lo, hi], slightly stretched (a non-uniform grid). */
static void nodes(double lo, double hi, size_t n, int decreasing, double *x) {
  for (size_t i = 0; i < n; i++) {
    const double s = (double)i / (double)(n - 1), t = s + 0.2 * s * (1.0 - s);
    x[decreasing ? n - 1 - i : i] = lo + (hi - lo) * t;
  }
}

/* One case: rank R (1..3), axis 0 of n0 nodes, the window [w0, w1]; compares with the full plan
 * at m points of the window (x1, x2 on a few values each), returns the number of mismatches. */
static int compare_case(const axis_case *c, int R, size_t n0, double w0, double w1, int *npoints) {
  const size_t n1 = R > 1 ? 9 : 1, n2 = R > 2 ? 5 : 1, N = n0 * n1 * n2;
  double x0[40], x1[9], x2[5];
  const double lo0 = c->scale == EWDLS_INTERP_EVEN ? 0.0 : (c->scale == EWDLS_INTERP_LOG ? 0.2 : -1.0);
  nodes(lo0, 4.0, n0, c->decreasing, x0);
  nodes(-1.0, 2.0, n1, 0, x1);
  nodes(0.5, 3.0, n2, 0, x2);
  const ewdls_interp_axis ax[3] = {{"x", n0, x0, c->scale}, {"y", n1, x1, EWDLS_INTERP_LINEAR}, {"z", n2, x2, EWDLS_INTERP_LINEAR}};
  double *v = malloc(N * sizeof *v), *e = malloc(N * sizeof *e), *ebad = malloc(N * sizeof *ebad);
  for (size_t i = 0; i < n0; i++)
    for (size_t j = 0; j < n1; j++)
      for (size_t k = 0; k < n2; k++) {
        const size_t l = (i * n1 + j) * n2 + k;
        v[l] = f3(x0[i], R > 1 ? x1[j] : 0.3, R > 2 ? x2[k] : 1.0);
        e[l] = 1e-6 * (1.0 + (double)((i * 7 + j * 3 + k) % 5));
      }
  const double win[2] = {w0, w1};
  size_t first = 0, count = 0;
  int s = ewdls_interp_window_nodes(&ax[0], win, &first, &count);
  EWDLS_CHECK(s == 0 && count >= 1 && first + count <= n0, "%s: window nodes: %s", c->what, ewdls_status_message());
  if (s) return 1;
  if (w0 == w1) /* one point: the 6-node reference rule's window at most */
    EWDLS_CHECK(count <= 6, "%s: one point needs %zu nodes, more than the reference rule's 6", c->what, count);
  for (size_t i = 0; i < n0; i++) /* what the plan must not read: NaN and negative errors */
    for (size_t l = 0; l < n1 * n2; l++)
      ebad[i * n1 * n2 + l] = i >= first && i < first + count ? e[i * n1 * n2 + l] : (l % 2 ? NAN : -1.0);
  ewdls_interp_plan *full = NULL, *part = NULL;
  s = ewdls_interp_plan_alloc("f", R, ax, v, e, &full);
  if (!s) s = ewdls_interp_plan_alloc_window("f", R, ax, v, ebad, win, &part);
  EWDLS_CHECK(s == 0, "%s: plans: %s", c->what, ewdls_status_message());
  int bad = 0;
  for (int a = 0; !s && a <= 12; a++) {
    const double x = w0 + (w1 - w0) * a / 12.0;
    ewdls_interp_line *lf = NULL, *lp = NULL;
    if (R == 2) {
      s = ewdls_interp_line_alloc(full, x, &lf);
      if (!s) s = ewdls_interp_line_alloc(part, x, &lp);
      EWDLS_CHECK(s == 0, "%s: lines at %g: %s", c->what, x, ewdls_status_message());
    }
    for (int b = 0; !s && b <= (R > 1 ? 10 : 0); b++)
      for (int k = 0; !s && k <= (R > 2 ? 3 : 0); k++) {
        const double pt[3] = {x, -1.0 + 3.0 * b / 10.0, 0.5 + 2.5 * k / 3.0};
        ewdls_interp_value rf, rp, rn[2], rl = {NAN, NAN, NAN};
        double vf = NAN, vp = NAN;
        s = ewdls_interp_eval(full, pt, &rf);
        if (!s) s = ewdls_interp_eval(part, pt, &rp);
        if (!s) s = ewdls_interp_value_only(full, pt, &vf);
        if (!s) s = ewdls_interp_value_only(part, pt, &vp);
        ewdls_interp_point p;
        if (!s) s = ewdls_interp_locate(full, pt, EWDLS_INTERP_WITH_ESTIMATE, &p);
        const ewdls_interp_plan *both[2] = {part, full};
        if (!s) s = ewdls_interp_eval_at_n(both, 2, &p, rn); /* plans of different windows together */
        if (!s && R == 2) {
          const ewdls_interp_line *l1[1] = {lp};
          ewdls_interp_point q;
          s = ewdls_interp_line_locate(lp, pt, &q);
          if (!s) s = ewdls_interp_line_eval_n(l1, 1, &q, &rl);
        }
        EWDLS_CHECK(s == 0, "%s: eval at (%g, %g, %g): %s", c->what, pt[0], pt[1], pt[2], ewdls_status_message());
        bad += !s && !(equal(&rf, &rp) && vf == vp && equal(&rn[0], &rf) && equal(&rn[1], &rf) &&
                      (R != 2 || equal(&rl, &rf)));
        ++*npoints;
      }
    ewdls_interp_line_free(lf);
    ewdls_interp_line_free(lp);
  }
  ewdls_interp_plan_free(full);
  ewdls_interp_plan_free(part);
  free(v), free(e), free(ebad);
  return bad + (s != 0);
}

static void test_same_bits(void) {
  const axis_case cases[] = {{"linear", EWDLS_INTERP_LINEAR, 0},
                             {"log", EWDLS_INTERP_LOG, 0},
                             {"even", EWDLS_INTERP_EVEN, 0},
                             {"decreasing", EWDLS_INTERP_LINEAR, 1}};
  for (size_t c = 0; c < sizeof cases / sizeof *cases; c++)
    for (int R = 1; R <= 3; R++) {
      const int even = cases[c].scale == EWDLS_INTERP_EVEN;
      const double lo = even ? -4.0 : (cases[c].scale == EWDLS_INTERP_LOG ? 0.2 : -1.0), hi = 4.0;
      double xn[40];
      const size_t n0 = 23;
      nodes(even ? 0.0 : lo, hi, n0, cases[c].decreasing, xn);
      const double node = xn[7], mid = 0.5 * (xn[11] + xn[12]);
      /* one point: on a node, in a cell, at each end; ranges: inside, across 0, everything */
      const double w[][2] = {{node, node}, {mid, mid}, {lo, lo}, {hi, hi}, {fmin(xn[5], xn[9]), fmax(xn[5], xn[9])}, {lo, lo + 0.3}, {lo, hi},
                             {even ? -1.1 : mid, even ? 0.7 : mid + 0.4}};
      for (size_t k = 0; k < sizeof w / sizeof *w; k++) {
        int n = 0;
        const int bad = compare_case(&cases[c], R, n0, w[k][0], w[k][1], &n);
        EWDLS_CHECK(bad == 0 && n > 0, "%s rank %d window [%g, %g]: %d of %d points differ from the full plan",
                    cases[c].what, R, w[k][0], w[k][1], bad, n);
      }
    }
}

/* Short axes: 1 to 6 nodes (the rules' windows cover the whole axis, or nearly). */
static void test_short_axes(void) {
  const axis_case c = {"short", EWDLS_INTERP_LINEAR, 0};
  for (size_t n0 = 2; n0 <= 7; n0++) {
    int n = 0;
    const int bad = compare_case(&c, 2, n0, 0.1, 0.1, &n);
    EWDLS_CHECK(bad == 0 && n > 0, "%zu nodes: %d of %d points differ", n0, bad, n);
  }
}

static void test_refusals(void) {
  const size_t n0 = 15, n1 = 6;
  double x0[15], x1[6], v[15 * 6];
  nodes(0.0, 7.0, n0, 0, x0);
  nodes(0.0, 1.0, n1, 0, x1);
  for (size_t l = 0; l < n0 * n1; l++) v[l] = f3(x0[l / n1], x1[l % n1], 0.0);
  const ewdls_interp_axis ax[2] = {{"qperp", n0, x0, EWDLS_INTERP_EVEN}, {"qpar", n1, x1, EWDLS_INTERP_LINEAR}};
  const double win[2] = {1.0, 1.5};
  ewdls_interp_plan *p = NULL;
  int s = ewdls_interp_plan_alloc_window("S2", 2, ax, v, NULL, win, &p);
  EWDLS_CHECK(s == 0, "plan: %s", ewdls_status_message());
  /* far outside the window but inside the grid: refused, naming the window */
  ewdls_interp_value r;
  const double far[2] = {5.0, 0.5};
  s = ewdls_interp_eval(p, far, &r);
  EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "window") && strstr(ewdls_status_message(), "S2"),
              "point outside the window: status %d '%s'", s, ewdls_status_message());
  double val;
  s = ewdls_interp_value_only(p, far, &val);
  EWDLS_CHECK(s == EWDLS_ERANGE, "value outside the window: status %d", s);
  ewdls_interp_line *l = NULL;
  s = ewdls_interp_line_alloc(p, -5.0, &l);
  EWDLS_CHECK(s == EWDLS_ERANGE && l == NULL, "line outside the window: status %d '%s'", s, ewdls_status_message());
  /* outside the grid: the usual range message, before any window */
  const double out[2] = {9.0, 0.5};
  s = ewdls_interp_eval(p, out, &r);
  EWDLS_CHECK(s == EWDLS_ERANGE && strstr(ewdls_status_message(), "stored grid"), "outside the grid: '%s'",
              ewdls_status_message());
  ewdls_interp_plan_free(p);
  /* bad windows */
  const double empty[2] = {2.0, 1.0}, nan[2] = {NAN, 1.0}, beyond[2] = {1.0, 8.0};
  size_t first, count;
  ewdls_interp_plan *q = NULL;
  s = ewdls_interp_plan_alloc_window("S2", 2, ax, v, NULL, empty, &q);
  EWDLS_CHECK(s == EWDLS_EINVAL && q == NULL, "empty window: status %d", s);
  s = ewdls_interp_window_nodes(&ax[0], empty, &first, &count);
  EWDLS_CHECK(s == EWDLS_EINVAL, "empty window nodes: status %d", s);
  s = ewdls_interp_plan_alloc_window("S2", 2, ax, v, NULL, nan, &q);
  EWDLS_CHECK(s == EWDLS_EINVAL && q == NULL, "NaN window: status %d", s);
  s = ewdls_interp_plan_alloc_window("S2", 2, ax, v, NULL, beyond, &q);
  EWDLS_CHECK(s == EWDLS_ERANGE && q == NULL, "window beyond the grid: status %d", s);
  ewdls_status_clear();
}

int main(void) {
  ewdls_status_init();
  test_same_bits();
  test_short_axes();
  test_refusals();
  return ewdls_test_finish();
}
