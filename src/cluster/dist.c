/* dist.c: plan/execute for the distinct part H2_dist (ewdls_dist.h).
 *
 * Derivation, conventions and measured accuracy: docs/derivations/distinct-part.md.
 * Inside this file lengths are in units of the radius a: k = kappa a = kd/2,
 * q = Q_par a = qpar/2, p = Q_perp a = qperp/2.
 */
#include "ewdls_dist.h"
#include "gsl_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_bessel.h>

#define NZ_MAX 64
#define NK_MAX 3
/* First lateral edge (end of the contact panel [rho_min, RHO0]); later edges double. */
#define RHO0 4.0
/* Gauss-Legendre points per sub-interval of a product rule; a sub-interval spans at most
 * SUB_PHASE radians of the kernel's oscillation (20 GL points integrate cos over 6 rad to
 * ~1e-16 relative, together with the degree <= 64 interpolant). */
#define GL_N 20
#define SUB_PHASE 6.0
/* The asymptotic Bessel expansion is used beyond x = X_ASYM (next term < 1e-11). */
#define X_ASYM 60.0

struct ewdls_dist_plan {
  size_t np;
  ewdls_dist_point *pts;
  size_t *pq; /* point -> index of its q in q[] */
  size_t nq;
  double *q; /* distinct Q_par a */
  /* The (u, delta) weights depend on the point only through k (u) and (k, p) (delta):
   * they are stored once per distinct value, so a grid of 2e5 points costs megabytes. */
  size_t *pk, *pkp; /* point -> index into k[], kp[] */
  size_t nk, nkp;
  double *k;  /* distinct kappa a */
  double *kp; /* distinct (kappa a, Q_perp a) pairs, interleaved */
  int N, Nz;
  int Nc; /* Clenshaw-Curtis intervals of the contact panel [rho_min, RHO0] (>= N) */
  size_t nu, nd;
  double *u, *dd;
  int K; /* common lateral panels [E_k, E_k+1], k < K, E_k = RHO0 2^k */
  size_t npair;
  int *pm;     /* pair -> number of common panels used */
  size_t *off; /* pair -> first configuration */
  size_t nconf;
  double *cz1, *cz2, *crho;
  double *wfirst, *wfirst_h; /* [nd][nq][3][Nc+1], [nd][nq][3][Nc/2+1] */
  double *wcom, *wcom_h;     /* [K][nq][3][N+1], half */
  double *tailI;             /* [K+1][nq][3][2]: int_{E_m}^inf rho^{1-p} J_n(q rho) */
  double *wu, *wuh;          /* [nk][nu] */
  double *wdc, *wdch, *wds, *wdsh; /* [nkp][nd] */
  int tail_pow[2];
  /* panel edges of u and delta (u_edges, d_edges): nup, ndp panels, the first ncp of
   * delta in angle; kept for the weights, computed after the configurations */
  double ue[64], de[64];
  int nup, ndp, ncp;
  /* weights done (ewdls_dist_plan_weights_part): per q (lateral), per k (u), per (k, p)
   * (delta); each part writes its own flags, so parts on threads do not race */
  unsigned char *q_done, *k_done, *kp_done;
};

/* ------------------------------------------------------------ presets */

int ewdls_dist_accuracy_preset(int level, ewdls_dist_accuracy *acc) {
  if (!acc) return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_accuracy_preset: NULL acc");
  static const int nz[3] = {4, 8, 12};
  static const double rf[3] = {6.0, 10.0, 16.0};
  if (level < 0 || level > 2)
    return ewdls_status_set(EWDLS_EINVAL, "accuracy level %d not in 0..2", level);
  acc->n_z = nz[level];
  acc->n_rho = nz[level];
  acc->tail = 36.0;
  acc->rho_factor = rf[level];
  acc->tail_pow[0] = 3;
  acc->tail_pow[1] = 5;
  return EWDLS_SUCCESS;
}

/* ------------------------------------------------------------ product rules */

typedef void (*kern_fn)(double x, const void *par, double *out);

/* Clenshaw-Curtis points on [0, 1]: t_j = (1 - cos(j pi/N))/2. */
static double cc_point(int j, int N) { return 0.5 * (1.0 - cos(M_PI * (double)j / (double)N)); }

/* Barycentric Lagrange basis on the CC points (Berrut & Trefethen: weights (-1)^j, halved
 * at the ends); ell[j], j = 0..N, at t. */
static void cc_basis(double t, int N, double *ell) {
  double s = 0.0;
  for (int j = 0; j <= N; j++) {
    double d = t - cc_point(j, N);
    if (d == 0.0) {
      for (int k = 0; k <= N; k++) ell[k] = (k == j);
      return;
    }
    double lam = ((j & 1) ? -1.0 : 1.0) * ((j == 0 || j == N) ? 0.5 : 1.0);
    ell[j] = lam / d;
    s += ell[j];
  }
  for (int j = 0; j <= N; j++) ell[j] /= s;
}

/* Weights of the panel [a, b] (quad 1: x = a + (b-a) t^2; quad 2: x = 2 sin(a + (b-a) t), a, b
 * angles, the contact region delta = 2 sin(theta), rho_min = 2 cos(theta); else x = a + (b-a) t)
 * such that
 * int_a^b f(x) K_k(x) dx ~ sum_j wf[k(N+1)+j] f(x(t_j)) (degree-N interpolant in t) and
 * wh[k(N/2+1)+i] the same with the degree-N/2 interpolant on the even nodes.  omega bounds
 * the kernel's phase rate |d phase/dx|.  Accumulates (+=). */
static void product_weights(double a, double b, int quad, int N, double omega, kern_fn K,
                            const void *kp, int nk, const gsl_integration_glfixed_table *gl,
                            double *wf, double *wh) {
  const int Nh = N / 2;
  double ell[NZ_MAX + 1], ellh[NZ_MAX / 2 + 1], kv[NK_MAX];
  double phase = omega * (b - a) * (quad ? 2.0 : 1.0);
  long m = 1 + (long)(phase / SUB_PHASE);
  for (long s = 0; s < m; s++) {
    double t0 = (double)s / (double)m, t1 = (double)(s + 1) / (double)m;
    for (size_t g = 0; g < gl->n; g++) {
      double t, wt;
      gsl_integration_glfixed_point(t0, t1, g, &t, &wt, gl);
      double x, dx;
      if (quad == 1) {
        x = a + (b - a) * t * t;
        dx = 2.0 * (b - a) * t * wt;
      } else if (quad == 2) {
        double th = a + (b - a) * t;
        x = 2.0 * sin(th);
        dx = 2.0 * cos(th) * (b - a) * wt;
      } else {
        x = a + (b - a) * t;
        dx = (b - a) * wt;
      }
      K(x, kp, kv);
      cc_basis(t, N, ell);
      cc_basis(t, Nh, ellh);
      for (int k = 0; k < nk; k++) {
        double c = dx * kv[k];
        for (int j = 0; j <= N; j++) wf[k * (N + 1) + j] += c * ell[j];
        for (int i = 0; i <= Nh; i++) wh[k * (Nh + 1) + i] += c * ellh[i];
      }
    }
  }
}

static void kern_lateral(double x, const void *par, double *out) {
  double q = *(const double *)par, y = q * x;
  /* J_n of a finite argument fails only by underflow (tiny y), where the value GSL
   * returns, 0, is the answer: the guard keeps GSL from aborting there */
  out[0] = x * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J0(y));
  out[1] = x * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J1(y));
  out[2] = x * EWDLS_GSL_DOUBLE(gsl_sf_bessel_Jn(2, y));
}

typedef struct {
  double k, p;
} zpar;

static void kern_u(double x, const void *par, double *out) {
  const zpar *z = par;
  out[0] = exp(-z->k * x);
}

static void kern_d(double x, const void *par, double *out) {
  const zpar *z = par;
  double e = exp(-0.5 * z->k * x);
  out[0] = e * cos(z->p * x);
  out[1] = e * sin(z->p * x);
}

/* ------------------------------------------------------------ lateral tail integrals */

typedef struct {
  int n;
  double mu; /* exponent of x */
} tail_par;

static double tail_f(double x, void *vp) {
  const tail_par *t = vp;
  return pow(x, t->mu) * EWDLS_GSL_DOUBLE(gsl_sf_bessel_Jn(t->n, x));
}

/* E(beta) = int_X^inf x^beta e^{ix} dx (beta < 0, X >= X_ASYM) by repeated integration by
 * parts: E = e^{iX} sum_k i^{k+1} beta(beta-1)..(beta-k+1) X^{beta-k}; the terms fall like
 * k/X until k ~ X, so about 20 of them reach 1e-17 at X = 60. */
static void tail_eix(double beta, double X, double *c, double *s) {
  double re = 0.0, im = 0.0, t = pow(X, beta), t0 = fabs(t);
  for (int k = 0; k < 40; k++) {
    /* i^{k+1}: k = 0 -> i, 1 -> -1, 2 -> -i, 3 -> 1 */
    switch (k & 3) {
      case 0: im += t; break;
      case 1: re -= t; break;
      case 2: im -= t; break;
      default: re += t; break;
    }
    double nt = t * (beta - k) / X;
    if (fabs(nt) < 1e-17 * t0 || fabs(nt) > fabs(t)) break;
    t = nt;
  }
  double cx = cos(X), sx = sin(X);
  *c = cx * re - sx * im;
  *s = sx * re + cx * im;
}

/* int_X^inf x^mu J_n(x) dx for X >= X_ASYM with Hankel's expansion
 * J_n(x) = sqrt(2/(pi x)) [cos x (P cos phi + Q sin phi) + sin x (P sin phi - Q cos phi)],
 * phi = n pi/2 + pi/4, m = 4 n^2, P = 1 - (m-1)(m-9)/(128 x^2) + (m-1)(m-9)(m-25)(m-49)/(98304 x^4),
 * Q = (m-1)/(8x) - (m-1)(m-9)(m-25)/(3072 x^3) (next terms < 1e-11 relative at x = 60). */
static double tail_asym(int n, double mu, double X) {
  const double m = 4.0 * n * n, phi = n * M_PI_2 + M_PI_4, cp = cos(phi), sp = sin(phi);
  const double Pe[5] = {1.0, 0.0, -(m - 1) * (m - 9) / 128.0, 0.0,
                        (m - 1) * (m - 9) * (m - 25) * (m - 49) / 98304.0};
  const double Qe[5] = {0.0, (m - 1) / 8.0, 0.0, -(m - 1) * (m - 9) * (m - 25) / 3072.0, 0.0};
  double sum = 0.0;
  for (int e = 0; e < 5; e++) {
    double c, s;
    tail_eix(mu - 0.5 - e, X, &c, &s);
    sum += c * (Pe[e] * cp + Qe[e] * sp) + s * (Pe[e] * sp - Qe[e] * cp);
  }
  return sqrt(2.0 / M_PI) * sum;
}

/* int_X^inf x^{1-p} J_n(x) dx (p = 0 in the Abel sense, the forward delta(Q_par) term
 * dropped as in S2_dist).  Returns a GSL status. */
static int tail_unit(int p, int n, double X, gsl_integration_workspace *w1, double *res) {
  double r = 0.0, e = 0.0;
  int st = GSL_SUCCESS;
  if (p == 0) {
    /* (x J1)' = x J0; J2 = 2 J1/x - J0 and int_X^inf J1 = J0(X); x J1 = -x J0'. */
    if (n == 0) *res = -X * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J1(X));
    else if (n == 2) *res = 2.0 * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J0(X)) + X * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J1(X));
    else {
      tail_par t0 = {0, 0.0};
      gsl_function F = {tail_f, &t0};
      st = EWDLS_GSL(gsl_integration_qag(&F, 0.0, X, 1e-15, 1e-13, w1->limit, GSL_INTEG_GAUSS61, w1, &r, &e));
      if (st == GSL_EROUND) st = GSL_SUCCESS;
      *res = X * EWDLS_GSL_DOUBLE(gsl_sf_bessel_J0(X)) + 1.0 - r;
    }
    return st;
  }
  const double mu = 1.0 - p, Xe = X + X_ASYM;
  tail_par t0 = {n, mu};
  gsl_function F0 = {tail_f, &t0};
  /* absolute goal relative to the size of the integrand at X (round-off, GSL_EROUND, is
   * accepted: it means the goal is below the integrand's own rounding) */
  const double goal = 1e-15 * pow(fmax(X, 1.0), mu - 0.5);
  st = EWDLS_GSL(gsl_integration_qag(&F0, X, Xe, goal, 1e-12, w1->limit, GSL_INTEG_GAUSS61, w1, &r, &e));
  if (st == GSL_EROUND) st = GSL_SUCCESS;
  *res = r + tail_asym(n, mu, Xe);
  return st;
}

/* ------------------------------------------------------------ plan */

static int check_acc(const ewdls_dist_accuracy *acc) {
  if (acc->n_z < 2 || acc->n_z > NZ_MAX || (acc->n_z & 1) || acc->n_rho < 2 ||
      acc->n_rho > NZ_MAX || (acc->n_rho & 1))
    return ewdls_status_set(EWDLS_EINVAL, "n_z = %d, n_rho = %d must be even in [2, %d]", acc->n_z,
                            acc->n_rho, NZ_MAX);
  if (!(acc->tail >= 5.0 && acc->tail <= 700.0))
    return ewdls_status_set(EWDLS_EINVAL, "tail = %g not in [5, 700]", acc->tail);
  if (!(acc->rho_factor >= 1.0 && acc->rho_factor <= 1e3))
    return ewdls_status_set(EWDLS_EINVAL, "rho_factor = %g not in [1, 1000]", acc->rho_factor);
  if (acc->tail_pow[0] < 0 || acc->tail_pow[1] <= acc->tail_pow[0] || acc->tail_pow[1] > 12 ||
      acc->tail_pow[0] == 2)
    return ewdls_status_set(EWDLS_EINVAL, "tail powers %d, %d: need 0 <= p0 < p1 <= 12, p0 != 2",
                            acc->tail_pow[0], acc->tail_pow[1]);
  return EWDLS_SUCCESS;
}

void ewdls_dist_plan_free(ewdls_dist_plan *P) {
  if (!P) return;
  free(P->pts);
  free(P->pq);
  free(P->q);
  free(P->pk);
  free(P->pkp);
  free(P->k);
  free(P->kp);
  free(P->u);
  free(P->dd);
  free(P->pm);
  free(P->off);
  free(P->cz1);
  free(P->cz2);
  free(P->crho);
  free(P->wfirst);
  free(P->wfirst_h);
  free(P->wcom);
  free(P->wcom_h);
  free(P->tailI);
  free(P->wu);
  free(P->wuh);
  free(P->wdc);
  free(P->wdch);
  free(P->wds);
  free(P->wdsh);
  free(P->q_done);
  free(P->k_done);
  free(P->kp_done);
  free(P);
}

/* Panel edges: u: 0, 0.25, 1, 4, ... (x4) up to >= umax; delta: 0, 2, 3, 4, 6, 10, ...
 * (2 + 2^k) up to >= dmax.  Returns the number of panels. */
static int u_edges(double umax, double *e) {
  int n = 0;
  e[n++] = 0.0;
  double x = 0.25;
  while (1) {
    e[n++] = x;
    if (x >= umax || n > 60) break;
    x *= 4.0;
  }
  return n - 1;
}
/* delta edges: the contact region [0, 2] in nc panels of equal angle theta (delta = 2 sin theta,
 * stored as angles in e[0..nc]), then 3, 4, 6, 10, ... (2 + 2^k) up to >= dmax. */
static int d_edges(double dmax, int nc, double *e) {
  int n = 0;
  for (int i = 0; i <= nc; i++) e[n++] = M_PI_2 * (double)i / (double)nc;
  e[n - 1] = 2.0; /* from here on: delta itself */
  double x = 1.0;
  while (e[n - 1] < dmax && n < 60) {
    e[n++] = 2.0 + x;
    x *= 2.0;
  }
  return n - 1;
}

static double rho_min_of(double d) {
  if (d >= 2.0) return 0.0;
  double r = sqrt((2.0 - d) * (2.0 + d));
  for (int it = 0; it < 8 && r * r + d * d < 4.0; it++) r = nextafter(r, INFINITY); /* rounding */
  return r;
}

/* Index of (x, y) among the n distinct entries of list (stride 1: x only, 2: (x, y)),
 * appended if new.  Scans from the end: grids list points in runs of equal values. */
static size_t distinct_index(double *list, size_t *n, double x, double y, int stride) {
  for (size_t j = *n; j-- > 0;)
    if (list[stride * j] == x && (stride == 1 || list[stride * j + 1] == y)) return j;
  list[stride * *n] = x;
  if (stride == 2) list[stride * *n + 1] = y;
  return (*n)++;
}

int ewdls_dist_plan_alloc_configs(size_t np, const ewdls_dist_point *pts, const ewdls_dist_accuracy *acc,
                                  ewdls_dist_plan **out) {
  *out = NULL;
  if (!pts || !acc || np == 0)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_plan_alloc: empty point list or NULL argument");
  int cs = check_acc(acc);
  if (cs) return cs;
  for (size_t i = 0; i < np; i++) {
    if (!(pts[i].kd > 0.0 && isfinite(pts[i].kd)) || !(pts[i].qpar > 0.0 && isfinite(pts[i].qpar)) ||
        !isfinite(pts[i].qperp))
      return ewdls_status_set(EWDLS_EDOM, "point %zu (kd %g, qpar %g, qperp %g): need kd > 0, qpar > 0, finite", i,
                              pts[i].kd, pts[i].qpar, pts[i].qperp);
  }
  ewdls_dist_plan *P = calloc(1, sizeof *P);
  int fail = !P;
  if (fail) goto done;
  P->np = np;
  P->N = acc->n_rho;
  P->Nz = acc->n_z;
  P->tail_pow[0] = acc->tail_pow[0];
  P->tail_pow[1] = acc->tail_pow[1];
  const int N = P->N, Nh = N / 2, Nz = P->Nz;
  P->pts = malloc(np * sizeof *P->pts);
  P->pq = malloc(np * sizeof *P->pq);
  P->q = malloc(np * sizeof *P->q);
  P->pk = malloc(np * sizeof *P->pk);
  P->pkp = malloc(np * sizeof *P->pkp);
  P->k = malloc(np * sizeof *P->k);
  P->kp = malloc(2 * np * sizeof *P->kp);
  if (!P->pts || !P->pq || !P->q || !P->pk || !P->pkp || !P->k || !P->kp) { fail = 1; goto done; }
  memcpy(P->pts, pts, np * sizeof *pts);
  double kmin = INFINITY, qmax = 0.0;
  for (size_t i = 0; i < np; i++) {
    const double q = 0.5 * pts[i].qpar, k = 0.5 * pts[i].kd, p = 0.5 * pts[i].qperp;
    P->pq[i] = distinct_index(P->q, &P->nq, q, 0.0, 1);
    P->pk[i] = distinct_index(P->k, &P->nk, k, 0.0, 1);
    P->pkp[i] = distinct_index(P->kp, &P->nkp, k, p, 2);
    kmin = fmin(kmin, k);
    qmax = fmax(qmax, q);
  }
  /* Contact panel: its interpolant of M (xi ln xi at contact, under the quadratic map) is
   * integrated against J_n(q rho), and the embedded half rule estimates the error only if
   * both rules resolve the kernel: at least one interval per period 2 pi/q over the panel's
   * length (<= RHO0).  Measured (docs/accuracy.md, test_dist_brute 0 1 2): 4 intervals at
   * q a = 10 (0.63 per period) left the draft estimate 14x too small; 8 (1.3) held. */
  int Nc = N;
  {
    const double need = qmax * RHO0 / (2.0 * M_PI);
    while (Nc < need && Nc + 2 <= NZ_MAX) Nc += 2;
  }
  P->Nc = Nc;
  const int Nch = Nc / 2;
  /* (u, delta) nodes: shared panel ends, global index panel*Nz + j. */
  double *const ue = P->ue, *const de = P->de;
  /* contact region: the lateral kernel J_n(q rho_min) makes T oscillate in theta with phase
   * rate <= 2 q; at most 0.4 n_z rad per panel (measured: 1e-8 with the identity test). */
  int ncp = (int)ceil(M_PI * qmax / (0.4 * Nz));
  if (ncp < 1) ncp = 1;
  if (ncp > 40) ncp = 40;
  int nup = u_edges(acc->tail / kmin, ue), ndp = d_edges(2.0 * acc->tail / kmin, ncp, de);
  P->nup = nup, P->ndp = ndp, P->ncp = ncp;
  P->nu = (size_t)nup * Nz + 1;
  P->nd = (size_t)ndp * Nz + 1;
  P->u = malloc(P->nu * sizeof *P->u);
  P->dd = malloc(P->nd * sizeof *P->dd);
  if (!P->u || !P->dd) { fail = 1; goto done; }
  for (int p = 0; p < nup; p++)
    for (int j = 0; j <= Nz; j++) {
      double t = cc_point(j, Nz);
      P->u[p * Nz + j] = p == 0 ? ue[1] * t * t : ue[p] + (ue[p + 1] - ue[p]) * t;
    }
  for (int p = 0; p < ndp; p++)
    for (int j = 0; j <= Nz; j++) {
      double t = cc_point(j, Nz);
      if (p < ncp) { /* angle panel; de[ncp] holds delta = 2, i.e. angle pi/2 */
        double hi = (p == ncp - 1) ? M_PI_2 : de[p + 1];
        P->dd[p * Nz + j] = (p == ncp - 1 && j == Nz) ? 2.0 : 2.0 * sin(de[p] + (hi - de[p]) * t);
      }
      else
        P->dd[p * Nz + j] = de[p] + (de[p + 1] - de[p]) * t;
    }
  P->u[0] = 0.0;
  P->dd[0] = 0.0;
  /* pairs and configurations */
  P->npair = P->nu * P->nd;
  P->pm = malloc(P->npair * sizeof *P->pm);
  P->off = malloc((P->npair + 1) * sizeof *P->off);
  if (!P->pm || !P->off) { fail = 1; goto done; }
  P->K = 1;
  size_t nc = 0;
  for (size_t i = 0; i < P->nu; i++)
    for (size_t j = 0; j < P->nd; j++) {
      double z2 = 1.0 + P->u[i] + P->dd[j], target = acc->rho_factor * (z2 + 2.0);
      int m = 1;
      while (RHO0 * ldexp(1.0, m) < target && m < 60) m++;
      size_t pr = i * P->nd + j;
      P->pm[pr] = m;
      if (m > P->K) P->K = m;
      P->off[pr] = nc;
      nc += (size_t)Nc + (size_t)m * N + 1;
    }
  P->off[P->npair] = nc;
  P->nconf = nc;
  P->cz1 = malloc(nc * sizeof *P->cz1);
  P->cz2 = malloc(nc * sizeof *P->cz2);
  P->crho = malloc(nc * sizeof *P->crho);
  if (!P->cz1 || !P->cz2 || !P->crho) { fail = 1; goto done; }
  for (size_t i = 0; i < P->nu; i++)
    for (size_t j = 0; j < P->nd; j++) {
      size_t pr = i * P->nd + j, o = P->off[pr], L = (size_t)Nc + (size_t)P->pm[pr] * N + 1;
      double z1 = 1.0 + P->u[i], z2 = z1 + P->dd[j], rm = rho_min_of(P->dd[j]);
      for (size_t r = 0; r < L; r++) {
        double rho;
        if (r <= (size_t)Nc) {
          double t = cc_point((int)r, Nc);
          rho = r == 0 ? rm : (r == (size_t)Nc ? RHO0 : rm + (RHO0 - rm) * t * t);
        } else {
          size_t k = (r - 1 - Nc) / N, jj = r - Nc - k * N;
          double a = RHO0 * ldexp(1.0, (int)k);
          rho = jj == (size_t)N ? 2.0 * a : a + a * cc_point((int)jj, N);
        }
        if (r == 0) { /* contact: admissible for the rounded z2 - z1 as well */
          const double dz = z2 - z1;
          /* the solver's admissibility test is hypot(rho, dz) >= 2 (src/config/config.c) */
          if (hypot(rho, dz) < 2.0) rho = fmax(rho, sqrt(fmax(0.0, (2.0 - dz) * (2.0 + dz))));
          for (int it = 0; it < 16 && hypot(rho, dz) < 2.0; it++) rho = nextafter(rho, INFINITY);
        }
        P->cz1[o + r] = z1;
        P->cz2[o + r] = z2;
        P->crho[o + r] = rho;
      }
    }
  /* lateral weights */
  const size_t nq = P->nq, sf = (size_t)N + 1, sh = (size_t)Nh + 1, sfc = (size_t)Nc + 1, shc = (size_t)Nch + 1;
  P->wfirst = calloc(P->nd * nq * 3 * sfc, sizeof(double));
  P->wfirst_h = calloc(P->nd * nq * 3 * shc, sizeof(double));
  P->wcom = calloc((size_t)P->K * nq * 3 * sf, sizeof(double));
  P->wcom_h = calloc((size_t)P->K * nq * 3 * sh, sizeof(double));
  P->tailI = calloc((size_t)(P->K + 1) * nq * 3 * 2, sizeof(double));
  if (!P->wfirst || !P->wfirst_h || !P->wcom || !P->wcom_h || !P->tailI) { fail = 1; goto done; }
  /* (u, delta) weights: per distinct k (u) and per distinct (k, p) (delta) */
  P->wu = calloc(P->nk * P->nu, sizeof(double));
  P->wuh = calloc(P->nk * P->nu, sizeof(double));
  P->wdc = calloc(P->nkp * P->nd, sizeof(double));
  P->wdch = calloc(P->nkp * P->nd, sizeof(double));
  P->wds = calloc(P->nkp * P->nd, sizeof(double));
  P->wdsh = calloc(P->nkp * P->nd, sizeof(double));
  if (!P->wu || !P->wuh || !P->wdc || !P->wdch || !P->wds || !P->wdsh) { fail = 1; goto done; }
  P->q_done = calloc(P->nq, 1);
  P->k_done = calloc(P->nk, 1);
  P->kp_done = calloc(P->nkp, 1);
  if (!P->q_done || !P->k_done || !P->kp_done) fail = 1;
done:
  if (fail) {
    ewdls_dist_plan_free(P);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the H2_dist plan");
  }
  *out = P;
  return EWDLS_SUCCESS;
}

/* The weights of the q values, k values and (k, p) pairs with index = part (mod nparts):
 * each is computed alone into its own slice of the arrays, by the same operations in the
 * same order whatever the split, so the plan is bitwise that of one part. */
int ewdls_dist_plan_weights_part(ewdls_dist_plan *P, size_t part, size_t nparts) {
  if (!P) return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_plan_weights_part: NULL plan");
  if (nparts == 0 || part >= nparts)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_plan_weights_part: part %zu of %zu", part, nparts);
  gsl_integration_glfixed_table *gl = EWDLS_GSL_ALLOC(gsl_integration_glfixed_table_alloc(GL_N));
  gsl_integration_workspace *w1 = EWDLS_GSL_ALLOC(gsl_integration_workspace_alloc(2000));
  if (!gl || !w1) {
    gsl_integration_glfixed_table_free(gl);
    gsl_integration_workspace_free(w1);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the H2_dist plan's weights");
  }
  int gsl_st = GSL_SUCCESS;
  const int N = P->N, Nh = N / 2, Nz = P->Nz, Nc = P->Nc, Nch = Nc / 2;
  const int nup = P->nup, ndp = P->ndp, ncp = P->ncp;
  const double *const ue = P->ue, *const de = P->de;
  const size_t nq = P->nq, sf = (size_t)N + 1, sh = (size_t)Nh + 1, sfc = (size_t)Nc + 1, shc = (size_t)Nch + 1;
  for (size_t iq = part; iq < nq; iq += nparts) {
    const double q = P->q[iq];
    for (size_t j = 0; j < P->nd; j++) {
      size_t b = (j * nq + iq) * 3;
      if (j > 0 && P->dd[j] >= 2.0 && P->dd[j - 1] >= 2.0) { /* rho_min = 0: same as j - 1 */
        memcpy(P->wfirst + b * sfc, P->wfirst + (b - nq * 3) * sfc, 3 * sfc * sizeof(double));
        memcpy(P->wfirst_h + b * shc, P->wfirst_h + (b - nq * 3) * shc, 3 * shc * sizeof(double));
        continue;
      }
      product_weights(rho_min_of(P->dd[j]), RHO0, 1, Nc, q, kern_lateral, &q, 3, gl,
                      P->wfirst + b * sfc, P->wfirst_h + b * shc);
    }
    for (int k = 0; k < P->K; k++) {
      size_t b = ((size_t)k * nq + iq) * 3;
      double a = RHO0 * ldexp(1.0, k);
      product_weights(a, 2.0 * a, 0, N, q, kern_lateral, &q, 3, gl, P->wcom + b * sf,
                      P->wcom_h + b * sh);
    }
    for (int m = 1; m <= P->K; m++)
      for (int n = 0; n < 3; n++)
        for (int t = 0; t < 2; t++) {
          int p = P->tail_pow[t];
          double R = RHO0 * ldexp(1.0, m), v = 0.0;
          int st = tail_unit(p, n, q * R, w1, &v);
          if (st && !gsl_st) gsl_st = st;
          /* int_R^inf rho^{1-p} J_n(q rho) drho = q^{p-2} int_{qR}^inf x^{1-p} J_n(x) dx */
          P->tailI[(((size_t)m * nq + iq) * 3 + n) * 2 + t] = pow(q, p - 2) * v;
        }
  }
  const int nzh = Nz / 2;
  for (size_t i = part; i < P->nk; i += nparts) {
    zpar zp = {P->k[i], 0.0};
    double wf[2 * (NZ_MAX + 1)], wh[2 * (NZ_MAX / 2 + 1)];
    for (int p = 0; p < nup; p++) {
      memset(wf, 0, sizeof wf);
      memset(wh, 0, sizeof wh);
      product_weights(ue[p], ue[p + 1], p == 0, Nz, zp.k, kern_u, &zp, 1, gl, wf, wh);
      for (int j = 0; j <= Nz; j++) P->wu[i * P->nu + (size_t)p * Nz + j] += wf[j];
      for (int j = 0; j <= nzh; j++) P->wuh[i * P->nu + (size_t)p * Nz + 2 * j] += wh[j];
    }
  }
  for (size_t i = part; i < P->nkp; i += nparts) {
    zpar zp = {P->kp[2 * i], P->kp[2 * i + 1]};
    double wf[2 * (NZ_MAX + 1)], wh[2 * (NZ_MAX / 2 + 1)];
    for (int p = 0; p < ndp; p++) {
      memset(wf, 0, sizeof wf);
      memset(wh, 0, sizeof wh);
      double lo = de[p], hi = (p == ncp - 1) ? M_PI_2 : de[p + 1];
      product_weights(lo, hi, p < ncp ? 2 : 0, Nz, fabs(zp.p) + 0.5 * zp.k, kern_d, &zp, 2, gl, wf, wh);
      for (int j = 0; j <= Nz; j++) {
        P->wdc[i * P->nd + (size_t)p * Nz + j] += wf[j];
        P->wds[i * P->nd + (size_t)p * Nz + j] += wf[Nz + 1 + j];
      }
      for (int j = 0; j <= nzh; j++) {
        P->wdch[i * P->nd + (size_t)p * Nz + 2 * j] += wh[j];
        P->wdsh[i * P->nd + (size_t)p * Nz + 2 * j] += wh[nzh + 1 + j];
      }
    }
  }
  gsl_integration_glfixed_table_free(gl);
  gsl_integration_workspace_free(w1);
  if (gsl_st)
    return ewdls_status_set(EWDLS_EFAILED, "H2_dist plan: lateral tail integral failed (%s)", gsl_strerror(gsl_st));
  for (size_t i = part; i < nq; i += nparts) P->q_done[i] = 1;
  for (size_t i = part; i < P->nk; i += nparts) P->k_done[i] = 1;
  for (size_t i = part; i < P->nkp; i += nparts) P->kp_done[i] = 1;
  return EWDLS_SUCCESS;
}

int ewdls_dist_plan_alloc(size_t np, const ewdls_dist_point *pts, const ewdls_dist_accuracy *acc,
                          ewdls_dist_plan **out) {
  int s = ewdls_dist_plan_alloc_configs(np, pts, acc, out);
  if (!s && (s = ewdls_dist_plan_weights_part(*out, 0, 1))) {
    ewdls_dist_plan_free(*out);
    *out = NULL;
  }
  return s;
}

void ewdls_dist_plan_configs(const ewdls_dist_plan *P, size_t *n, const double **z1,
                             const double **z2, const double **rho) {
  if (n) *n = P ? P->nconf : 0;
  if (z1) *z1 = P ? P->cz1 : NULL;
  if (z2) *z2 = P ? P->cz2 : NULL;
  if (rho) *rho = P ? P->crho : NULL;
}

/* ------------------------------------------------------------ execute */

enum { C_PAR, C_ZZ, C_X, C_Y, NC };

/* Lateral transforms of one pair for q index iq: T[c] (full rule), Th[c] (half rule),
 * Te[c] (tail uncertainty), c = par (rr(J0-J2) + pp(J0+J2)), zz J0, rz J1, zr J1. */
static void lateral(const ewdls_dist_plan *P, size_t pr, size_t j, size_t iq,
                    const double (*mu)[3][3], double *T, double *Th, double *Te) {
  const int N = P->N, Nh = N / 2, Nc = P->Nc, m = P->pm[pr];
  const size_t nq = P->nq, o = P->off[pr];
  double acc[5][3], acch[5][3]; /* components rr, pp, zz, rz, zr x kernels J0, J1, J2 */
  static const int comp[5][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 2}, {2, 0}};
  memset(acc, 0, sizeof acc);
  memset(acch, 0, sizeof acch);
  for (int pan = -1; pan < m; pan++) {
    const double *wf, *wh;
    size_t r0;
    int n_pan; /* intervals of this panel: Nc (contact) or N */
    if (pan < 0) {
      n_pan = Nc;
      wf = P->wfirst + (j * nq + iq) * 3 * ((size_t)Nc + 1);
      wh = P->wfirst_h + (j * nq + iq) * 3 * ((size_t)Nc / 2 + 1);
      r0 = 0;
    } else {
      n_pan = N;
      wf = P->wcom + ((size_t)pan * nq + iq) * 3 * ((size_t)N + 1);
      wh = P->wcom_h + ((size_t)pan * nq + iq) * 3 * ((size_t)Nh + 1);
      r0 = (size_t)Nc + (size_t)pan * N;
    }
    const int n_half = n_pan / 2;
    for (int c = 0; c < 5; c++)
      for (int n = 0; n < 3; n++) {
        double s = 0.0, sh2 = 0.0;
        for (int r = 0; r <= n_pan; r++) s += wf[n * (n_pan + 1) + r] * mu[o + r0 + r][comp[c][0]][comp[c][1]];
        for (int r = 0; r <= n_half; r++)
          sh2 += wh[n * (n_half + 1) + r] * mu[o + r0 + 2 * r][comp[c][0]][comp[c][1]];
        acc[c][n] += s;
        acch[c][n] += sh2;
      }
  }
  /* tail beyond rho_max = E_m: A rho^-p0 + B rho^-p1 through rho_max and 0.75 rho_max */
  const size_t L = (size_t)Nc + (size_t)m * N, Lm = L - (size_t)Nh;
  const double r1 = P->crho[o + L], r2 = P->crho[o + Lm];
  const int p0 = P->tail_pow[0], p1 = P->tail_pow[1];
  const double a11 = pow(r1, -p0), a12 = pow(r1, -p1), a21 = pow(r2, -p0), a22 = pow(r2, -p1);
  const double det = a11 * a22 - a12 * a21;
  const double *I = P->tailI + ((size_t)m * nq + iq) * 3 * 2;
  double tl[5][3], te[5][3];
  for (int c = 0; c < 5; c++) {
    double f1 = mu[o + L][comp[c][0]][comp[c][1]], f2 = mu[o + Lm][comp[c][0]][comp[c][1]];
    double A = (f1 * a22 - f2 * a12) / det, B = (a11 * f2 - a21 * f1) / det, A1 = f1 / a11;
    for (int n = 0; n < 3; n++) {
      tl[c][n] = A * I[n * 2] + B * I[n * 2 + 1];
      te[c][n] = fabs(tl[c][n] - A1 * I[n * 2]);
    }
  }
  /* combinations (docs/derivations/distinct-part.md eq. (D6)) */
  double f[5][3], fh[5][3];
  for (int c = 0; c < 5; c++)
    for (int n = 0; n < 3; n++) {
      f[c][n] = acc[c][n] + tl[c][n];
      fh[c][n] = acch[c][n] + tl[c][n];
    }
  T[C_PAR] = f[0][0] - f[0][2] + f[1][0] + f[1][2];
  Th[C_PAR] = fh[0][0] - fh[0][2] + fh[1][0] + fh[1][2];
  Te[C_PAR] = te[0][0] + te[0][2] + te[1][0] + te[1][2];
  T[C_ZZ] = f[2][0];
  Th[C_ZZ] = fh[2][0];
  Te[C_ZZ] = te[2][0];
  T[C_X] = f[3][1];
  Th[C_X] = fh[3][1];
  Te[C_X] = te[3][1];
  T[C_Y] = f[4][1];
  Th[C_Y] = fh[4][1];
  Te[C_Y] = te[4][1];
}

static int plan_weights_done(const ewdls_dist_plan *P) {
  for (size_t i = 0; i < P->nq; i++)
    if (!P->q_done[i]) return 0;
  for (size_t i = 0; i < P->nk; i++)
    if (!P->k_done[i]) return 0;
  for (size_t i = 0; i < P->nkp; i++)
    if (!P->kp_done[i]) return 0;
  return 1;
}

int ewdls_dist_execute(const ewdls_dist_plan *P, const double (*mu)[3][3], ewdls_dist_value *out) {
  return ewdls_dist_execute_part(P, mu, 0, 1, out);
}

int ewdls_dist_execute_part(const ewdls_dist_plan *P, const double (*mu)[3][3], size_t part, size_t nparts,
                            ewdls_dist_value *out) {
  if (!P || !mu || !out) return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_execute: NULL argument");
  if (nparts == 0 || part >= nparts)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_execute_part: part %zu of %zu", part, nparts);
  if (!plan_weights_done(P))
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_dist_execute: the plan's weights are incomplete "
                            "(ewdls_dist_plan_weights_part not called for every part)");
  for (size_t i = 0; i < P->nconf; i++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        if (!isfinite(mu[i][a][b]))
          return ewdls_status_set(EWDLS_EINVAL, "mu12 sample %zu (z1 %g, z2 %g, rho %g) not finite", i,
                                  P->cz1[i], P->cz2[i], P->crho[i]);
  const size_t np = P->npair;
  double *T = malloc(np * 3 * NC * sizeof *T);
  if (!T) return ewdls_status_set(EWDLS_ENOMEM, "ewdls_dist_execute: out of memory");
  double *Th = T + np * NC, *Te = T + 2 * np * NC;
  for (size_t iq = part; iq < P->nq; iq += nparts) {
    for (size_t i = 0; i < P->nu; i++)
      for (size_t j = 0; j < P->nd; j++) {
        size_t pr = i * P->nd + j;
        lateral(P, pr, j, iq, mu, T + pr * NC, Th + pr * NC, Te + pr * NC);
      }
    for (size_t ip = 0; ip < P->np; ip++) {
      if (P->pq[ip] != iq) continue;
      const size_t ik = P->pk[ip], ikp = P->pkp[ip];
      const double *wu = P->wu + ik * P->nu, *wuh = P->wuh + ik * P->nu;
      const double *wc = P->wdc + ikp * P->nd, *wch = P->wdch + ikp * P->nd;
      const double *ws = P->wds + ikp * P->nd, *wsh = P->wdsh + ikp * P->nd;
      double s[4] = {0}, sh[4] = {0}, se[4] = {0};
      for (size_t i = 0; i < P->nu; i++) {
        double r[4] = {0}, rh[4] = {0}, re[4] = {0};
        for (size_t j = 0; j < P->nd; j++) {
          const size_t pr = i * P->nd + j;
          const double *t = T + pr * NC, *th = Th + pr * NC, *te = Te + pr * NC;
          r[0] += wc[j] * t[C_PAR];
          r[1] += wc[j] * t[C_ZZ];
          r[2] += wc[j] * (t[C_X] - t[C_Y]);
          r[3] += ws[j] * (t[C_X] + t[C_Y]);
          rh[0] += wch[j] * th[C_PAR];
          rh[1] += wch[j] * th[C_ZZ];
          rh[2] += wch[j] * (th[C_X] - th[C_Y]);
          rh[3] += wsh[j] * (th[C_X] + th[C_Y]);
          re[0] += fabs(wc[j]) * te[C_PAR];
          re[1] += fabs(wc[j]) * te[C_ZZ];
          re[2] += fabs(wc[j]) * (te[C_X] + te[C_Y]);
          re[3] += fabs(ws[j]) * (te[C_X] + te[C_Y]);
        }
        for (int c = 0; c < 4; c++) {
          s[c] += wu[i] * r[c];
          sh[c] += wuh[i] * rh[c];
          se[c] += fabs(wu[i]) * re[c];
        }
      }
      const double k = 0.5 * P->pts[ip].kd, e = exp(-k);
      const double pref[4] = {1.5 * k * e, 3.0 * k * e, 3.0 * k * e, -3.0 * k * e};
      ewdls_result *o[4] = {&out[ip].par, &out[ip].perp, &out[ip].hi, &out[ip].hr};
      for (int c = 0; c < 4; c++) {
        o[c]->val = pref[c] * s[c];
        o[c]->err = fabs(pref[c]) * (fabs(s[c] - sh[c]) + se[c]) + 1e-15 * fabs(o[c]->val);
      }
    }
  }
  free(T);
  return EWDLS_SUCCESS;
}
