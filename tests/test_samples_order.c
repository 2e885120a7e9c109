/* test_samples_order.c: the self part's order choice by error estimate (gen/samples.h
 * samples_order_chosen, samples_key_self; docs/generator.md "Orders by configuration").
 *
 * 1. The rule: a self-part sample is solved two orders lower exactly where the a priori
 *    envelope of its embedded order step is below SAMPLES_STEP_TOL (the boundary computed
 *    from the constants, not copied), one step down only and never below order 6, with
 *    its lower order as far below as asked; samples_key (the distinct part's) keeps the order it is given.
 * 2. Honesty, against an independent converged reference (order 16) at separated
 *    configurations where the rule lowers the order, just beyond the boundary and further,
 *    with sphere 2 touching the wall (the envelope's worst case) below sphere 1 at low,
 *    mid and large heights, and with both spheres up:
 *    a. the measured embedded step of the chosen sample in the self part's quantities (the
 *       mu11 combinations (xx + yy)/2 and zz) is below the envelope's prediction (the model
 *       is an upper bound, as the choice assumes);
 *    b. the chosen sample's error against the reference, in mu11 and in all of mu12, is
 *       contained in its stored estimate (its step in the same components), up to what
 *       today's order-8 sample misses as well (its own error against the same reference:
 *       with a sphere at the wall the convergence is algebraic and no order step holds it,
 *       docs/hydrodynamics.md "Embedded lower order");
 *    c. in mu11 the chosen sample is within SAMPLES_STEP_TOL of the reference beyond that
 *       same residual: choosing it costs at most the tolerance the rule promises.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../gen/samples.h"
#include "ewdls_pair.h"
#include "ewdls_self.h"
#include "ewdls_test.h"
#include "ewdls_wall.h"

/* OpenBLAS, when it is the CBLAS: one BLAS thread, as in ewdls-gen. */
extern void openblas_set_num_threads(int) __attribute__((weak));

#define LREF 16
/* the containment checks' floor, 1e-3 of the tolerance (see their use) */
#define FLOOR (1e-3 * SAMPLES_STEP_TOL)

static double g11(const ewdls_pair_result *r, int c) {
  return c ? r->mu11[2][2] : 0.5 * (r->mu11[0][0] + r->mu11[1][1]);
}

/* max over the self part's two mu11 combinations */
static double diff11(const ewdls_pair_result *a, const ewdls_pair_result *b) {
  return fmax(fabs(g11(a, 0) - g11(b, 0)), fabs(g11(a, 1) - g11(b, 1)));
}

/* max over the nine mu12 components */
static double diff12(const ewdls_pair_result *a, const ewdls_pair_result *b) {
  double m = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) m = fmax(m, fabs(a->mu12[i][j] - b->mu12[i][j]));
  return m;
}

static void rule(void) {
  /* where the envelope meets the tolerance: A (sstar / 10)^-P = tol */
  const double sstar = 10.0 * pow(SAMPLES_STEP6_A / SAMPLES_STEP_TOL, 1.0 / SAMPLES_STEP6_P);
  EWDLS_CHECK(sstar > SAMPLES_STEP_SMIN, "boundary %g inside the calibrated range s >= %g", sstar, SAMPLES_STEP_SMIN);
  /* just inside and just outside the boundary (1e-9 relative: far above the rounding of pow) */
  EWDLS_CHECK(samples_order_chosen(8, sstar * (1 - 1e-9)) == 8, "order 8 kept inside s* = %g", sstar);
  EWDLS_CHECK(samples_order_chosen(8, sstar * (1 + 1e-9)) == 6, "order 8 -> 6 beyond s* = %g", sstar);
  EWDLS_CHECK(samples_order_chosen(10, sstar * (1 + 1e-9)) == 8, "order 10 -> 8 (one step) beyond s*");
  EWDLS_CHECK(samples_order_chosen(10, 2.0) == 10, "close pair keeps its order");
  EWDLS_CHECK(samples_order_chosen(6, 1e3) == 6 && samples_order_chosen(4, 1e3) == 4, "orders <= 6 kept");
  EWDLS_CHECK(samples_order_chosen(8, 0.5 * (SAMPLES_STEP_SMIN + 2.0)) == 8, "uncalibrated range keeps L");
  const double s = 2.0 * sstar;
  /* the self part's fine rule (no lower order) and coarse rule (L - 2 embedded) */
  ewdls_cache_key k = samples_key_self(1.5, 1.5 + 0.6 * s, 0.8 * s, 8, 0);
  EWDLS_CHECK(k.order == 6 && k.order_low == 0 && !k.wall_only, "fine-rule key (%d, %d, %d)", k.order, k.order_low,
              k.wall_only);
  k = samples_key_self(1.5, 1.5 + 0.6 * s, 0.8 * s, 8, 6);
  EWDLS_CHECK(k.order == 6 && k.order_low == 4 && !k.wall_only, "coarse-rule key (%d, %d, %d)", k.order, k.order_low,
              k.wall_only);
  EWDLS_CHECK(k.z1 == 1.5 && k.z2 == 1.5 + 0.6 * s && k.rho == 0.8 * s, "configuration kept");
  k = samples_key_self(1.5, 2.5, 3.0, 8, 6);
  EWDLS_CHECK(k.order == 8 && k.order_low == 6 && !k.wall_only, "close key (%d, %d, %d)", k.order, k.order_low,
              k.wall_only);
  /* the distinct part's keys keep their order (its tiers; the envelope does not bound mu12) */
  k = samples_key(1.5, 1.5 + 0.6 * s, 0.8 * s, 8, 6);
  EWDLS_CHECK(k.order == 8 && k.order_low == 6 && !k.wall_only, "distinct key (%d, %d, %d)", k.order, k.order_low,
              k.wall_only);
  k = samples_key(3.0, 4.0, s, 4, 3);
  EWDLS_CHECK(k.order == 4 && k.order_low == 3 && k.wall_only, "far tier key (%d, %d, %d)", k.order, k.order_low,
              k.wall_only);
}

static void honesty(void) {
  const double sstar = 10.0 * pow(SAMPLES_STEP6_A / SAMPLES_STEP_TOL, 1.0 / SAMPLES_STEP6_P);
  /* (z1, z2, |r12| / s*): sphere 1 is the self part's sphere; the solver does not need
   * z1 <= z2.  Sphere 2 at the wall below a high sphere 1 is the envelope's worst case
   * (docs/generator.md); the last ones have both spheres away from the wall. */
  const double cfg[][3] = {
      {1.0001, 1.01, 1.001}, {1.05, 1.02, 1.5}, {1.05, 50.0, 1.001}, {4.0, 1.01, 1.001}, {10.0, 1.01, 2.0},
      {50.0, 1.05, 1.001},   {60.0, 1.05, 1.4},   {201.0, 1.1, 3.5},   {201.0, 1.1, 4.0},  {3.0, 3.0, 1.001},
      {20.0, 50.0, 3.0},
  };
  ewdls_twosphere_workspace *tw = NULL;
  ewdls_pair_workspace *w[EWDLS_PAIR_ORDER_MAX + 1] = {0};
  int s = ewdls_twosphere_alloc(0, &tw);
  EWDLS_CHECK(s == EWDLS_SUCCESS, "two-sphere tables");
  if (s) return;
  const ewdls_pair_options all = {EWDLS_PAIR_LUB_ALL, 1};
  int n = 0;
  for (size_t c = 0; c < sizeof cfg / sizeof *cfg; c++) {
    /* z2 given, s = fac * s*: rho from |r12|^2 = rho^2 + (z2 - z1)^2 */
    const double z1 = cfg[c][0], z2 = cfg[c][1], dist = cfg[c][2] * sstar;
    const double rho = sqrt(dist * dist - (z2 - z1) * (z2 - z1));
    const ewdls_cache_key k = samples_key_self(z1, z2, rho, 8, 6);
    EWDLS_CHECK(k.order == 6 && k.order_low == 4, "(%g, %g, %g): chosen (%d, %d)", z1, z2, rho, k.order, k.order_low);
    const int orders[3] = {k.order, 8, LREF};
    for (int i = 0; i < 3 && !s; i++)
      if (!w[orders[i]]) s = ewdls_pair_workspace_alloc_shared(orders[i], tw, &w[orders[i]]);
    ewdls_pair_result r, rl, r8, ref;
    if (!s) s = ewdls_pair_mobility_embedded(w[k.order], z1, z2, rho, &all, k.order_low, &r, &rl);
    if (!s) s = ewdls_pair_mobility(w[8], z1, z2, rho, &all, &r8);
    if (!s) s = ewdls_pair_mobility(w[LREF], z1, z2, rho, &all, &ref);
    EWDLS_CHECK(s == EWDLS_SUCCESS, "solves at (%g, %g, %g)", z1, z2, rho);
    if (s) break;
    const double step = diff11(&r, &rl), err = diff11(&r, &ref), resid = diff11(&r8, &ref);
    const double step12 = diff12(&r, &rl), err12 = diff12(&r, &ref), resid12 = diff12(&r8, &ref);
    const double bound = samples_step_bound(k.order, hypot(rho, z2 - z1));
    /* a: the envelope is an upper bound of the measured step (no tolerance: the
     * calibration claims an inequality) */
    EWDLS_CHECK(step <= bound, "(%g, %g, %g): step %.3g above the envelope %.3g", z1, z2, rho, step, bound);
    /* b: error within the stored estimate plus the order-8 sample's own residual, to
     * FLOOR = 1e-3 of the tolerance: below that the orders 6, 8 and 16 differ by the
     * solver's round-off near the wall (2e-13 at (1.05, 1.02, 55), with steps of 6e-15) */
    EWDLS_CHECK(err <= step + resid + FLOOR, "(%g, %g, %g): mu11 error %.3g > step %.3g + order-8 residual %.3g", z1,
                z2, rho, err, step, resid);
    EWDLS_CHECK(err12 <= step12 + resid12 + FLOOR, "(%g, %g, %g): mu12 error %.3g > step %.3g + order-8 residual %.3g",
                z1, z2, rho, err12, step12, resid12);
    /* c: the promised tolerance on top of today's residual (FLOOR as in b) */
    EWDLS_CHECK(err <= SAMPLES_STEP_TOL + resid + FLOOR, "(%g, %g, %g): error %.3g > tol + residual %.3g", z1, z2,
                rho, err, resid);
    n++;
  }
  EWDLS_CHECK(n == (int)(sizeof cfg / sizeof *cfg), "all %d configurations compared", n);
  for (int l = 0; l <= EWDLS_PAIR_ORDER_MAX; l++) ewdls_pair_workspace_free(w[l]);
  ewdls_twosphere_free(tw);
}

/* `test_samples_order --calibrate Z1 [SMIN]`: the data behind the envelope (not a check):
 * for every node with s >= SMIN (default SAMPLES_STEP_SMIN) of the standard self part's
 * coarse rule (8, 8, 8) at height Z1, the embedded steps 6 -> 4 and 8 -> 6 and the errors
 * of orders 6 and 8 against order LREF in the mu11 combinations, and step6 (s / 10)^P,
 * whose maximum over the calibration heights is SAMPLES_STEP6_A (gen/samples.h). */
static int calibrate(double z1, double smin) {
  const ewdls_self_rule_size size = {8, 8, 8};
  ewdls_self_rule *rl = NULL;
  ewdls_twosphere_workspace *tw = NULL;
  ewdls_pair_workspace *w6 = NULL, *w8 = NULL, *wr = NULL;
  int s = ewdls_self_rule_alloc(z1, &size, &rl);
  if (!s) s = ewdls_twosphere_alloc(0, &tw);
  if (!s) s = ewdls_pair_workspace_alloc_shared(6, tw, &w6);
  if (!s) s = ewdls_pair_workspace_alloc_shared(8, tw, &w8);
  if (!s) s = ewdls_pair_workspace_alloc_shared(LREF, tw, &wr);
  const ewdls_pair_options all = {EWDLS_PAIR_LUB_ALL, 1};
  if (!s) printf("z1 z2 rho s w step6 step8 err6 err8 step6*(s/10)^P\n");
  for (size_t i = 0; rl && i < rl->n && !s; i++) {
    const double d = hypot(rl->rho[i], rl->z2[i] - z1);
    if (d < smin) continue;
    ewdls_pair_result r6, l6, r8, l8, ref;
    s = ewdls_pair_mobility_embedded(w6, z1, rl->z2[i], rl->rho[i], &all, 4, &r6, &l6);
    if (!s) s = ewdls_pair_mobility_embedded(w8, z1, rl->z2[i], rl->rho[i], &all, 6, &r8, &l8);
    if (!s) s = ewdls_pair_mobility(wr, z1, rl->z2[i], rl->rho[i], &all, &ref);
    if (!s)
      printf("%g %.6g %.6g %.6g %.4g %.3e %.3e %.3e %.3e %.3e\n", z1, rl->z2[i], rl->rho[i], d, rl->w[i],
             diff11(&r6, &l6), diff11(&r8, &l8), diff11(&r6, &ref), diff11(&r8, &ref),
             diff11(&r6, &l6) * pow(d / 10.0, SAMPLES_STEP6_P));
  }
  if (s) fprintf(stderr, "calibration failed: %s\n", ewdls_status_message());
  ewdls_pair_workspace_free(w6);
  ewdls_pair_workspace_free(w8);
  ewdls_pair_workspace_free(wr);
  ewdls_twosphere_free(tw);
  ewdls_self_rule_free(rl);
  return s ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* `test_samples_order --far-shift Z1`: what the rule moves in the self part's integral
 * at height Z1 (not a check): the sum over the standard fine rule's (12, 12, 12) nodes
 * that the rule lowers (s >= s*) of w [g(order 6) - g(order 8)], i.e. Delta(with the
 * rule) - Delta(order 8 everywhere) for Delta_par and Delta_perp (units mu0). */
static int far_shift(double z1) {
  const ewdls_self_rule_size size = {12, 12, 12};
  ewdls_self_rule *rl = NULL;
  ewdls_twosphere_workspace *tw = NULL;
  ewdls_pair_workspace *w6 = NULL, *w8 = NULL;
  int s = ewdls_self_rule_alloc(z1, &size, &rl);
  if (!s) s = ewdls_twosphere_alloc(0, &tw);
  if (!s) s = ewdls_pair_workspace_alloc_shared(6, tw, &w6);
  if (!s) s = ewdls_pair_workspace_alloc_shared(8, tw, &w8);
  const ewdls_pair_options all = {EWDLS_PAIR_LUB_ALL, 1};
  double dpar = 0.0, dperp = 0.0;
  size_t n = 0;
  for (size_t i = 0; rl && i < rl->n && !s; i++) {
    if (samples_key_self(z1, rl->z2[i], rl->rho[i], 8, 0).order != 6) continue;
    ewdls_pair_result a, b;
    s = ewdls_pair_mobility(w6, z1, rl->z2[i], rl->rho[i], &all, &a);
    if (!s) s = ewdls_pair_mobility(w8, z1, rl->z2[i], rl->rho[i], &all, &b);
    dpar += rl->w[i] * (g11(&a, 0) - g11(&b, 0));
    dperp += rl->w[i] * (g11(&a, 1) - g11(&b, 1));
    n++;
  }
  if (!s)
    printf("z1 %g: %zu of %zu fine-rule nodes at order 6; Delta_par moves by %.3e, Delta_perp by %.3e\n", z1, n, rl->n,
           dpar, dperp);
  else
    fprintf(stderr, "far shift failed: %s\n", ewdls_status_message());
  ewdls_pair_workspace_free(w6);
  ewdls_pair_workspace_free(w8);
  ewdls_twosphere_free(tw);
  ewdls_self_rule_free(rl);
  return s ? EXIT_FAILURE : EXIT_SUCCESS;
}

/* `test_samples_order --estimate Z1`: gen/stage_self.c's value and stored estimate of
 * Delta(Z1) (fine rule (12, 12, 12) at order L; estimate |fine - coarse| + |coarse(L) -
 * coarse(lower)| with the coarse rule (8, 8, 8)), at order 8 everywhere and with the rule
 * (not a check).  The same solver for both, so the difference is the rule's alone. */
static int estimate(double z1) {
  const ewdls_self_rule_size fs = {12, 12, 12}, cs = {8, 8, 8};
  ewdls_self_rule *rule[2] = {NULL, NULL};
  ewdls_twosphere_workspace *tw = NULL;
  ewdls_pair_workspace *w[9] = {NULL};
  ewdls_result fpa, fpe;
  int s = ewdls_self_rule_alloc(z1, &fs, &rule[0]);
  if (!s) s = ewdls_self_rule_alloc(z1, &cs, &rule[1]);
  if (!s) s = ewdls_twosphere_alloc(0, &tw);
  if (!s) s = ewdls_pair_workspace_alloc_shared(6, tw, &w[6]);
  if (!s) s = ewdls_pair_workspace_alloc_shared(8, tw, &w[8]);
  if (!s) s = ewdls_wall_fpar_gap(z1 - 1.0, &fpa);
  if (!s) s = ewdls_wall_fperp_gap(z1 - 1.0, &fpe);
  const ewdls_pair_options all = {EWDLS_PAIR_LUB_ALL, 1};
  double a[2][3][2] = {{{0.0}}}; /* [order 8 everywhere, rule][fine, coarse, coarse lower][par, perp] */
  for (int v = 0; v < 2 && !s; v++)
    for (int r = 0; r < 3 && !s; r++) {
      const ewdls_self_rule *rl = rule[r ? 1 : 0];
      for (size_t j = 0; j < rl->n && !s; j++) {
        const ewdls_cache_key k = v ? samples_key_self(z1, rl->z2[j], rl->rho[j], 8, 6) : samples_key(z1, rl->z2[j], rl->rho[j], 8, 6);
        ewdls_pair_result x, xl;
        s = ewdls_pair_mobility_embedded(w[k.order], z1, rl->z2[j], rl->rho[j], &all, k.order_low, &x, &xl);
        const ewdls_pair_result *m = r == 2 ? &xl : &x;
        a[v][r][0] += rl->w[j] * (g11(m, 0) - fpa.val);
        a[v][r][1] += rl->w[j] * (g11(m, 1) - fpe.val);
      }
    }
  for (int v = 0; v < 2 && !s; v++)
    for (int c = 0; c < 2; c++)
      printf("z1 %g %s Delta_%s %.10f estimate %.3e (quadrature %.3e, truncation %.3e)\n", z1,
             v ? "rule:   " : "order 8:", c ? "perp" : "par ", a[v][0][c],
             fabs(a[v][0][c] - a[v][1][c]) + fabs(a[v][1][c] - a[v][2][c]), fabs(a[v][0][c] - a[v][1][c]),
             fabs(a[v][1][c] - a[v][2][c]));
  if (s) fprintf(stderr, "estimate failed: %s\n", ewdls_status_message());
  ewdls_pair_workspace_free(w[6]);
  ewdls_pair_workspace_free(w[8]);
  ewdls_twosphere_free(tw);
  ewdls_self_rule_free(rule[0]);
  ewdls_self_rule_free(rule[1]);
  return s ? EXIT_FAILURE : EXIT_SUCCESS;
}

int main(int argc, char **argv) {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  if (argc >= 3 && strcmp(argv[1], "--calibrate") == 0)
    return calibrate(atof(argv[2]), argc >= 4 ? atof(argv[3]) : SAMPLES_STEP_SMIN);
  if (argc >= 3 && strcmp(argv[1], "--far-shift") == 0) return far_shift(atof(argv[2]));
  if (argc >= 3 && strcmp(argv[1], "--estimate") == 0) return estimate(atof(argv[2]));
  rule();
  honesty();
  return ewdls_test_finish();
}
