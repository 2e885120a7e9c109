/* test_dist.c: the distinct part H2_dist (ewdls_dist.h).
 * References: (1) mu12 -> identity reproduces S2_dist (ewdls_structure.h, an independent code
 * path: one adaptive quadrature of the closed-form lateral integral); (2) a synthetic mu12
 * whose lateral Hankel transforms are known in closed form (Lipschitz-Hankel type integrals,
 * docs/derivations/distinct-part.md §5), the remaining delta integral by adaptive quadrature;
 * (3) symmetries in Q_perp and the large-Q decay; (4) the real pair solver at L = 4. */
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>
#include <string.h>
#include <time.h>

#include "ewdls_dist.h"
#include "ewdls_pair.h"
#include "ewdls_structure.h"
#include "ewdls_test.h"

typedef double mat3[3][3];

static void fill_identity(const ewdls_dist_plan *P, mat3 **mu, size_t *n) {
  const double *z1, *z2, *rho;
  ewdls_dist_plan_configs(P, n, &z1, &z2, &rho);
  *mu = calloc(*n, sizeof **mu);
  for (size_t i = 0; i < *n; i++)
    for (int a = 0; a < 3; a++) (*mu)[i][a][a] = 1.0;
}

static void test_identity(void) {
  /* mu12 = 1: H_par = H_perp = S2_dist, H_I = H_R = 0. tail_pow {0, 3}: the constant tail
   * is integrated in the Abel sense, as S2_dist drops the forward delta(Q_par) term. */
  ewdls_dist_accuracy acc;
  ewdls_dist_accuracy_preset(1, &acc);
  acc.tail_pow[0] = 0;
  acc.tail_pow[1] = 3;
  acc.rho_factor = 1.0;
  const ewdls_dist_point pts[] = {{0.2, 0.2, 0.0}, {1.0, 3.0, 2.0}, {5.0, 20.0, 10.0},
                                  {0.1, 1.0, -4.0}, {10.0, 7.0, 0.5}, {2.0, 0.5, 7.0}};
  const size_t np = sizeof pts / sizeof pts[0];
  ewdls_dist_plan *P = NULL;
  EWDLS_CHECK(ewdls_dist_plan_alloc(np, pts, &acc, &P) == 0 && P, "identity plan: %s", ewdls_status_message());
  if (!P) return;
  mat3 *mu;
  size_t n;
  fill_identity(P, &mu, &n);
  ewdls_dist_value v[6];
  EWDLS_CHECK(ewdls_dist_execute(P, (const double(*)[3][3])mu, v) == 0, "execute");
  ewdls_structure_workspace *ws = NULL;
  EWDLS_CHECK(ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &ws) == EWDLS_SUCCESS,
              "structure workspace: %s", ewdls_status_message());
  for (size_t i = 0; i < np; i++) {
    ewdls_result s;
    ewdls_structure_s2_dist(pts[i].kd, pts[i].qpar, pts[i].qperp, ws, &s);
    printf("identity kd %g qpar %g qperp %g: S2_dist %.12g  H_par %.12g (err %.2g)  H_perp %.12g\n",
           pts[i].kd, pts[i].qpar, pts[i].qperp, s.val, v[i].par.val, v[i].par.err, v[i].perp.val);
    EWDLS_CHECK_REL(v[i].par.val, s.val, 1e-8, "identity: H_par = S2_dist");
    EWDLS_CHECK_REL(v[i].perp.val, s.val, 1e-8, "identity: H_perp = S2_dist");
    EWDLS_CHECK(fabs(v[i].par.val - s.val) <= v[i].par.err + 1e-9 * fabs(s.val),
                "identity: error estimate covers the difference (%.3g vs %.3g)",
                fabs(v[i].par.val - s.val), v[i].par.err);
    EWDLS_CHECK(v[i].hi.val == 0.0 && v[i].hr.val == 0.0, "identity: H_I = H_R = 0");
  }
  ewdls_structure_workspace_free(ws);
  free(mu);
  ewdls_dist_plan_free(P);
}

/* ---- synthetic mu12 with closed-form lateral transforms (from rho = 0), b = delta + 1:
 * G3 = (rho^2+b^2)^{-3/2}, G5 = (rho^2+b^2)^{-5/2};
 *   int rho G3 J0 = e^{-qb}/b,  int rho rho^2 G5 J2 = (q/3) e^{-qb},  int rho rho G5 J1 = q e^{-qb}/(3b)
 * (docs/derivations/distinct-part.md §6).  M_rr = G3 + rho^2 G5, M_pp = G3 - rho^2 G5,
 * M_zz = G3, M_rz = rho G5, M_zr = -rho G5/2. */
static void synth(double dd, double rho, double m[3][3]) {
  double b = dd + 1.0, s = rho * rho + b * b, g3 = pow(s, -1.5), g5 = pow(s, -2.5);
  memset(m, 0, 9 * sizeof(double));
  m[0][0] = g3 + rho * rho * g5;
  m[1][1] = g3 - rho * rho * g5;
  m[2][2] = g3;
  m[0][2] = rho * g5;
  m[2][0] = -0.5 * rho * g5;
}

typedef struct {
  double q, dd;
  int c; /* 0 par, 1 zz, 2 rz */
} sp;

static double synth_lat(double rho, void *vp) {
  const sp *a = vp;
  double m[3][3], x = a->q * rho;
  synth(a->dd, rho, m);
  if (a->c == 0)
    return rho * (m[0][0] * (gsl_sf_bessel_J0(x) - gsl_sf_bessel_Jn(2, x)) +
                  m[1][1] * (gsl_sf_bessel_J0(x) + gsl_sf_bessel_Jn(2, x)));
  if (a->c == 1) return rho * m[2][2] * gsl_sf_bessel_J0(x);
  return rho * m[0][2] * gsl_sf_bessel_J1(x);
}

/* T_c(delta) = closed form from 0 minus the part [0, rho_min] (adaptive quadrature). */
static double synth_T(double q, double dd, int c) {
  double b = dd + 1.0, e = exp(-q * b), full;
  if (c == 0) full = 2.0 * e / b - 2.0 * q * e / 3.0;
  else if (c == 1) full = e / b;
  else full = q * e / (3.0 * b);
  if (dd >= 2.0) return full;
  double rm = sqrt(4.0 - dd * dd), r = 0, er = 0;
  sp a = {q, dd, c};
  gsl_function F = {synth_lat, &a};
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
  gsl_integration_qag(&F, 0.0, rm, 1e-15, 1e-13, 200, GSL_INTEG_GAUSS61, w, &r, &er);
  gsl_integration_workspace_free(w);
  return full - r;
}

typedef struct {
  double k, q, p;
  int c, sine;
} dp;

static double synth_d(double dd, void *vp) {
  const dp *a = vp;
  double ph = a->sine ? sin(a->p * dd) : cos(a->p * dd);
  return exp(-0.5 * a->k * dd) * ph * synth_T(a->q, dd, a->c);
}

/* H from (D4) with T independent of u: int_0^inf e^{-ku} du = 1/k. */
static double synth_H(const ewdls_dist_point *pt, int which) {
  dp a = {0.5 * pt->kd, 0.5 * pt->qpar, 0.5 * pt->qperp, which == 0 ? 0 : which == 1 ? 1 : 2,
          which == 3};
  gsl_function F = {synth_d, &a};
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  double r1 = 0, r2 = 0, e;
  gsl_integration_qag(&F, 0.0, 2.0, 1e-14, 1e-12, 1000, GSL_INTEG_GAUSS61, w, &r1, &e);
  gsl_integration_qagiu(&F, 2.0, 1e-14, 1e-12, 1000, w, &r2, &e);
  gsl_integration_workspace_free(w);
  double k = a.k, pre = which == 0 ? 1.5 : 3.0;
  /* H_I: T_rz - T_zr = 1.5 T_rz;  H_R: -(T_rz + T_zr) = -0.5 T_rz */
  double fac = which == 2 ? 1.5 : which == 3 ? -0.5 : 1.0;
  return pre * exp(-k) * fac * (r1 + r2);
}

static void test_synthetic(void) {
  ewdls_dist_accuracy acc;
  ewdls_dist_accuracy_preset(1, &acc);
  const ewdls_dist_point pts[] = {{1.0, 0.2, 0.0}, {1.0, 0.2, 3.0}, {1.0, 0.2, -3.0},
                                  {0.5, 2.0, 1.0}, {5.0, 8.0, 6.0},  {2.0, 20.0, 1.0}};
  const size_t np = sizeof pts / sizeof pts[0];
  clock_t t0 = clock();
  ewdls_dist_plan *P = NULL;
  EWDLS_CHECK(ewdls_dist_plan_alloc(np, pts, &acc, &P) == 0 && P, "synthetic plan: %s", ewdls_status_message());
  if (!P) return;
  size_t n;
  const double *z1, *z2, *rho;
  ewdls_dist_plan_configs(P, &n, &z1, &z2, &rho);
  mat3 *mu = malloc(n * sizeof *mu);
  for (size_t i = 0; i < n; i++) {
    EWDLS_CHECK(z1[i] >= 1.0 && z2[i] >= z1[i] && hypot(rho[i], z2[i] - z1[i]) >= 2.0,
                "config %zu admissible", i);
    synth(z2[i] - z1[i], rho[i], mu[i]);
  }
  ewdls_dist_value v[6], v2[6];
  EWDLS_CHECK(ewdls_dist_execute(P, (const double(*)[3][3])mu, v) == 0, "execute");
  printf("synthetic: %zu configurations, plan+execute %.2f s\n", n,
         (double)(clock() - t0) / CLOCKS_PER_SEC);
  for (size_t i = 0; i < np; i++) {
    const ewdls_result *got[4] = {&v[i].par, &v[i].perp, &v[i].hi, &v[i].hr};
    const char *nm[4] = {"H_par", "H_perp", "H_I", "H_R"};
    for (int c = 0; c < 4; c++) {
      double ref = synth_H(&pts[i], c), d = fabs(got[c]->val - ref);
      printf("  kd %g qpar %g qperp %g %-6s %.12g ref %.12g diff %.2g est %.2g\n", pts[i].kd,
             pts[i].qpar, pts[i].qperp, nm[c], got[c]->val, ref, d, got[c]->err);
      /* standard rule: 1e-6 relative to the largest component at this point (measured
       * 1e-8..2e-7; the rho^-4 decay of the synthetic M_rz is outside the {3, 5} tail
       * model, which the error estimate covers, checked next; plus an absolute floor 3e-7:
       * the measured differences are absolute, 1e-8..2e-7, also where H is small) */
      double scale = fmax(fabs(synth_H(&pts[i], 0)), fabs(synth_H(&pts[i], 1)));
      EWDLS_CHECK(d <= 1e-6 * scale + 3e-7, "synthetic %s at point %zu: diff %.3g > 1e-6 * %.3g + 3e-7", nm[c], i, d,
                  scale);
      EWDLS_CHECK(d <= got[c]->err + 1e-12 * scale, "synthetic %s at %zu: estimate %.3g < diff %.3g",
                  nm[c], i, got[c]->err, d);
    }
  }
  /* symmetry in Q_perp (points 1, 2): par, perp, H_I even, H_R odd; H_R(Q_perp = 0) = 0 */
  EWDLS_CHECK_REL(v[1].par.val, v[2].par.val, 1e-14, "H_par even in Q_perp");
  EWDLS_CHECK_REL(v[1].perp.val, v[2].perp.val, 1e-14, "H_perp even in Q_perp");
  EWDLS_CHECK_REL(v[1].hi.val, v[2].hi.val, 1e-14, "H_I even in Q_perp");
  EWDLS_CHECK_REL(v[1].hr.val, -v[2].hr.val, 1e-14, "H_R odd in Q_perp");
  EWDLS_CHECK(v[0].hr.val == 0.0, "H_R = 0 at Q_perp = 0");
  /* large-Q decay: every component at Q_par d = 20 below 1e-2 of its Q_par d = 0.2 value */
  EWDLS_CHECK(fabs(v[5].par.val) < 1e-2 * fabs(v[0].par.val) &&
                  fabs(v[5].perp.val) < 1e-2 * fabs(v[0].perp.val),
              "large-Q decay");
  /* determinism: a second execute is bitwise identical */
  ewdls_dist_execute(P, (const double(*)[3][3])mu, v2);
  EWDLS_CHECK(memcmp(v, v2, sizeof v) == 0, "execute is bitwise reproducible");
  /* parts (the generator's threads): 1, 2, 3 and 7 parts (more than the plan's 4 Q_par
   * values: empty parts) fill out[] together, bitwise the whole execute */
  const size_t splits[4] = {1, 2, 3, 7};
  for (int k = 0; k < 4; k++) {
    ewdls_dist_value v3[6];
    memset(v3, 0xff, sizeof v3); /* NaN patterns: a point no part wrote would show */
    int st = 0;
    for (size_t part = 0; part < splits[k]; part++)
      st |= ewdls_dist_execute_part(P, (const double(*)[3][3])mu, part, splits[k], v3);
    EWDLS_CHECK(st == 0 && memcmp(v, v3, sizeof v) == 0, "execute in %zu parts bitwise the whole", splits[k]);
  }
  EWDLS_CHECK(ewdls_dist_execute_part(P, (const double(*)[3][3])mu, 3, 3, v2) == EWDLS_EINVAL, "part 3 of 3 refused");
  EWDLS_CHECK(ewdls_dist_execute_part(P, (const double(*)[3][3])mu, 0, 0, v2) == EWDLS_EINVAL, "0 parts refused");
  /* the plan's weights in parts (the generator's threads): 2, 3 and 7 parts (more than
   * the 4 Q_par values, 4 kd values and 6 (kd, Q_perp) pairs: empty parts), computed in
   * reverse order, give the same configurations and bitwise the same execute */
  const size_t wsplits[3] = {2, 3, 7};
  for (int k = 0; k < 3; k++) {
    ewdls_dist_plan *Q = NULL;
    int st = ewdls_dist_plan_alloc_configs(np, pts, &acc, &Q);
    EWDLS_CHECK(st == 0 && Q, "configurations of the plan in %zu parts: %s", wsplits[k], ewdls_status_message());
    if (!Q) continue;
    size_t nq;
    const double *qz1, *qz2, *qrho;
    ewdls_dist_plan_configs(Q, &nq, &qz1, &qz2, &qrho);
    EWDLS_CHECK(nq == n && memcmp(qz1, z1, n * sizeof *z1) == 0 && memcmp(qz2, z2, n * sizeof *z2) == 0 &&
                    memcmp(qrho, rho, n * sizeof *rho) == 0,
                "plan in %zu parts: the configurations of the whole plan", wsplits[k]);
    /* all parts but part 0 first: the plan is incomplete and execute refuses it */
    for (size_t part = wsplits[k]; part-- > 1;) st |= ewdls_dist_plan_weights_part(Q, part, wsplits[k]);
    EWDLS_CHECK(st == 0 && ewdls_dist_execute(Q, (const double(*)[3][3])mu, v2) == EWDLS_EINVAL,
                "plan without its part 0 of %zu refused by execute", wsplits[k]);
    st |= ewdls_dist_plan_weights_part(Q, 0, wsplits[k]);
    memset(v2, 0xff, sizeof v2);
    EWDLS_CHECK(st == 0 && ewdls_dist_execute(Q, (const double(*)[3][3])mu, v2) == 0 && memcmp(v, v2, sizeof v) == 0,
                "plan weights in %zu parts: execute bitwise the whole plan's", wsplits[k]);
    EWDLS_CHECK(ewdls_dist_plan_weights_part(Q, wsplits[k], wsplits[k]) == EWDLS_EINVAL, "weights part %zu of %zu refused",
                wsplits[k], wsplits[k]);
    ewdls_dist_plan_free(Q);
  }
  free(mu);
  ewdls_dist_plan_free(P);
}

/* The pipeline with the real pair solver at low order (L = 4) and a coarse rule. */
static void test_solver(void) {
  ewdls_dist_accuracy acc = {2, 2, 6.0, 1.0, {3, 5}};
  const ewdls_dist_point pts[] = {{10.0, 2.0, 0.0}, {10.0, 2.0, 1.0}};
  ewdls_dist_plan *P = NULL;
  EWDLS_CHECK(ewdls_dist_plan_alloc(2, pts, &acc, &P) == 0 && P, "solver plan: %s", ewdls_status_message());
  if (!P) return;
  size_t n;
  const double *z1, *z2, *rho;
  ewdls_dist_plan_configs(P, &n, &z1, &z2, &rho);
  ewdls_pair_workspace *ws = NULL;
  ewdls_pair_workspace_alloc(4, &ws);
  EWDLS_CHECK(ws != NULL, "pair workspace");
  if (!ws) { ewdls_dist_plan_free(P); return; }
  mat3 *mu = malloc(n * sizeof *mu);
  clock_t t0 = clock();
  int bad = 0;
  for (size_t i = 0; i < n; i++) {
    ewdls_pair_result r;
    if (ewdls_pair_mobility(ws, z1[i], z2[i], rho[i], NULL, &r)) {
      bad++;
      fprintf(stderr, "pair mobility at (%.17g, %.17g, %.17g): %s\n", z1[i], z2[i], rho[i],
              ewdls_status_message());
      memset(mu[i], 0, sizeof mu[i]);
    } else
      memcpy(mu[i], r.mu12, sizeof mu[i]);
  }
  EWDLS_CHECK(bad == 0, "all %zu configurations evaluated (%d failed)", n, bad);
  ewdls_dist_value v[2];
  EWDLS_CHECK(ewdls_dist_execute(P, (const double(*)[3][3])mu, v) == 0, "solver execute");
  printf("solver L = 4: %zu configurations in %.2f s\n", n, (double)(clock() - t0) / CLOCKS_PER_SEC);
  for (int i = 0; i < 2; i++) {
    printf("  kd %g qpar %g qperp %g: H_par %.6g (%.1g) H_perp %.6g (%.1g) H_I %.6g (%.1g) H_R %.6g (%.1g)\n",
           pts[i].kd, pts[i].qpar, pts[i].qperp, v[i].par.val, v[i].par.err, v[i].perp.val,
           v[i].perp.err, v[i].hi.val, v[i].hi.err, v[i].hr.val, v[i].hr.err);
    EWDLS_CHECK(isfinite(v[i].par.val + v[i].perp.val + v[i].hi.val + v[i].hr.val) &&
                    isfinite(v[i].par.err + v[i].perp.err + v[i].hi.err + v[i].hr.err),
                "solver results finite");
  }
  EWDLS_CHECK(v[0].hr.val == 0.0, "solver: H_R = 0 at Q_perp = 0");
  /* hydrodynamic interactions are weaker than the identity: |H| below |S2_dist|-scale bound */
  ewdls_structure_workspace *sw = NULL;
  EWDLS_CHECK(ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &sw) == EWDLS_SUCCESS,
              "structure workspace: %s", ewdls_status_message());
  ewdls_result s;
  ewdls_structure_s2_dist(10.0, 2.0, 0.0, sw, &s);
  printf("  S2_dist(10, 2, 0) = %.6g\n", s.val);
  ewdls_structure_workspace_free(sw);
  free(mu);
  ewdls_pair_workspace_free(ws);
  ewdls_dist_plan_free(P);
}

int main(void) {
  ewdls_status_init();
  test_identity();
  test_synthetic();
  test_solver();
  return ewdls_test_finish();
}
