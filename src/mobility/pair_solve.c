/* pair_solve.c: workspace, assembly and solution of the multipole system.
 *
 * Unknowns: for each sphere j the Lamb surface coefficients c_j = (X, Y, Z) of its
 * own field, harmonics n = 1..L (real basis, pair_internal.h).  Boundary condition
 * on sphere j (no slip, rigid motion U_j + Omega_j x (r - R_j)): the own field has
 * surface coefficients c_j by construction (Lamb's solution), so
 *   c_j + P_j[incident_j(c)] = P_j[U_j + Omega_j x r^],
 * with incident_j the other sphere's field plus the wall images of both spheres
 * (Lorentz reflection) on sphere j's surface nodes, P_j the projection of
 * pair_transform.c.  The y -> -y mirror symmetry splits (I + K) c = b into two
 * real sectors of about half the size each (docs/derivations/pair.md).
 * Force and torque the fluid exerts on sphere j (docs/derivations/pair.md §6; Happel & Brenner
 * eqs. 3-2.46, 3-2.47, eta = a = 1):
 *   F = -4 pi grad(r^3 p_{-2}),  T = -8 pi grad(r^3 chi_{-2}),
 * with p_{-2} = (3 X_1 + Y_1)/(2 r^2), chi_{-2} = Z_1/(2 r^2); for the real
 * harmonics h_10 = k z/r, h_11^c = -k x/r, h_11^s = -k y/r, k = sqrt(3/(4 pi)):
 *   F = -2 pi k (-q_11^c, -q_11^s, q_10),  q = 3X + Y;   T = -4 pi k (-Z_11^c, -Z_11^s, Z_10).
 */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_permute_vector.h>

#include "ewdls_config.h"
#include "pair_internal.h"
#include "gsl_internal.h"

#define PAIR_BATCH 6

static int index_init(pair_index *ix, int L, int mmax) {
  ix->L = L;
  ix->mmax = mmax;
  const size_t n = (size_t)2 * 3 * (L + 1) * (L + 1);
  ix->idx = malloc(n * sizeof(int));
  if (!ix->idx) return ewdls_status_set(EWDLS_ENOMEM, "pair workspace: out of memory");
  for (size_t k = 0; k < n; k++) ix->idx[k] = -1;
  for (int sec = 0; sec < 2; sec++) {
    int cnt = 0;
    for (int t = 0; t < 3; t++) {
      const int cs = t == PAIR_Z ? 1 - sec : sec;
      for (int nn = 1; nn <= L; nn++)
        for (int m = cs; m <= nn && m <= mmax; m++)
          ix->idx[((sec * 3 + t) * (L + 1) + nn) * (L + 1) + m] = cnt++;
    }
    ix->ns[sec] = cnt;
  }
  return EWDLS_SUCCESS;
}

void ewdls_pair_workspace_free(ewdls_pair_workspace *ws) {
  if (!ws) return;
  pair_grid_free(ws);
  free(ws->tab_d);
  free(ws->tab_i);
  ewdls_twosphere_free(ws->tw_own);
  free(ws->full.idx);
  free(ws->axi.idx);
  free(ws->sub.idx);
  free(ws->sub_axi.idx);
  free(ws->coefbuf);
  free(ws->rot);
  free(ws->axial_K[0]);
  free(ws->axial_K[1]);
  free(ws->axial_tmp);
  free(ws->rhs);
  free(ws->self_scratch);
  pair_hcache_free(&ws->self_img);
  pair_hcache_free(&ws->one_sol);
  pair_hcache_free(&ws->one_sol_low);
  pair_hcache_free(&ws->wall_exact);
  free(ws->one_A);
  free(ws->one_perm);
  free(ws->one_x);
  for (int s = 0; s < 2; s++) {
    gsl_matrix *sub[2] = {ws->As[s], ws->Bs[s]};
    for (int k = 0; k < 2; k++)
      if (sub[k]) gsl_matrix_free(sub[k]);
    if (ws->A[s]) gsl_matrix_free(ws->A[s]);
    if (ws->B[s]) gsl_matrix_free(ws->B[s]);
    if (ws->perm[s]) gsl_permutation_free(ws->perm[s]);
  }
  free(ws);
}

/* Default grid: nth = L + 1 already makes the projection of degree-L fields exact
 * (tests/test_pair_harmonics.c); 3 extra nodes reduce the aliasing of the (not
 * band-limited) incident fields below the truncation error: at L = 6, 8, 12 the
 * friction changes by < 2% of the truncation error between nth = L + 4 and L + 10
 * (docs/hydrodynamics.md). */
static int default_nth(int L) { return L + 4; }

/* The six rigid motions U = e_g, Omega = e_{g-3} (x r^) on the unit sphere, projected
 * (pair_project, every m): the right-hand sides of every solve, the same for every
 * configuration and index (a projection of order m does not depend on mmax). */
static void rhs_project(ewdls_pair_workspace *ws) {
  const int ncoef = 6 * (ws->L + 1) * (ws->L + 1);
  double *cp[6];
  for (int g = 0; g < 6; g++) cp[g] = ws->rhs + (size_t)g * ncoef;
  for (int q = 0; q < ws->nnode; q++) {
    const double *e = ws->er + 3 * q;
    for (int g = 0; g < 6; g++) {
      double v[3] = {0, 0, 0};
      if (g < 3) {
        v[g] = 1.0;
      } else {
        double om[3] = {0, 0, 0};
        om[g - 3] = 1.0;
        v[0] = om[1] * e[2] - om[2] * e[1];
        v[1] = om[2] * e[0] - om[0] * e[2];
        v[2] = om[0] * e[1] - om[1] * e[0];
      }
      pair_put_node(ws, g, q, v);
    }
  }
  pair_project(ws, 6, ws->L, cp, NULL);
}

/* The constructor behind all others: *out = NULL on failure, status and message set. */
static int workspace_create(int L, int nth, const ewdls_twosphere_workspace *tw, int with_exact,
                            ewdls_pair_workspace **out) {
  *out = NULL;
  if (L < EWDLS_PAIR_ORDER_MIN || L > EWDLS_PAIR_ORDER_MAX)
    return ewdls_status_set(EWDLS_EINVAL, "pair workspace: order L = %d outside [%d, %d]", L,
                            EWDLS_PAIR_ORDER_MIN, EWDLS_PAIR_ORDER_MAX);
  if (nth <= 0) nth = default_nth(L);
  if (nth < L + 1 || nth > 4 * L + 16)
    return ewdls_status_set(EWDLS_EINVAL, "pair workspace: %d Gauss-Legendre nodes for L = %d", nth, L);
  ewdls_pair_workspace *ws = calloc(1, sizeof *ws);
  if (!ws) return ewdls_status_set(EWDLS_ENOMEM, "pair workspace: out of memory");
  int s;
  ws->L = L;
  ws->nmax = L + 2;
  ws->ntab = (ws->nmax + 1) * (ws->nmax + 2) / 2;
  ws->batch = PAIR_BATCH;
  if ((s = pair_grid_init(ws, nth)) || (s = index_init(&ws->full, L, L)) || (s = index_init(&ws->axi, L, 1))) {
    ewdls_pair_workspace_free(ws);
    return s;
  }
  if (tw || !with_exact) {
    ws->tw = tw;
  } else {
    if ((s = ewdls_twosphere_alloc(0, &ws->tw_own))) {
      ewdls_pair_workspace_free(ws);
      return s;
    }
    ws->tw = ws->tw_own;
  }
  ws->tab_d = malloc((size_t)ws->nnode * ws->ntab * sizeof(double complex));
  ws->tab_i = malloc((size_t)ws->nnode * ws->ntab * sizeof(double complex));
  int ok = ws->tab_d && ws->tab_i;
  for (int sec = 0; sec < 2 && ok; sec++) {
    const size_t n = 2 * (size_t)ws->full.ns[sec];
    ws->A[sec] = EWDLS_GSL_ALLOC(gsl_matrix_alloc(n, n));
    ws->B[sec] = EWDLS_GSL_ALLOC(gsl_matrix_alloc(n, 6));
    ws->perm[sec] = EWDLS_GSL_ALLOC(gsl_permutation_alloc(n));
    ws->axial_K[sec] = malloc((n / 2) * (n / 2) * sizeof(double));
    ok = ws->A[sec] && ws->B[sec] && ws->perm[sec] && ws->axial_K[sec];
  }
  const size_t n0 = (size_t)ws->full.ns[0], n1 = (size_t)ws->full.ns[1];
  ws->coefbuf = ok ? calloc((size_t)PAIR_BATCH * 6 * (L + 1) * (L + 1), sizeof(double)) : NULL;
  ws->rot = ok ? malloc(pair_rotation_size(L) * sizeof(double)) : NULL;
  ws->axial_tmp = ok ? malloc((n0 > n1 ? n0 * n0 : n1 * n1) * sizeof(double)) : NULL;
  ws->self_scratch = ok ? malloc((n0 * n0 + n1 * n1) * sizeof(double)) : NULL;
  ws->rhs = ok ? malloc((size_t)6 * 6 * (L + 1) * (L + 1) * sizeof(double)) : NULL;
  const size_t nbig = n0 > n1 ? n0 : n1;
  ws->one_A = ok ? malloc(nbig * nbig * sizeof(double)) : NULL;
  ws->one_perm = ok ? malloc(nbig * sizeof(size_t)) : NULL;
  ws->one_x = ok ? malloc(6 * (n0 + n1) * sizeof(double)) : NULL;
  ok = ok && ws->coefbuf && ws->rot && ws->axial_tmp && ws->self_scratch && ws->rhs && ws->one_A && ws->one_perm &&
       ws->one_x;
  pair_hcache_init(&ws->self_img, n0 * n0 + n1 * n1, PAIR_HCACHE_BYTES);
  pair_hcache_init(&ws->one_sol, 3 * (n0 + n1), PAIR_HCACHE_BYTES);
  pair_hcache_init(&ws->one_sol_low, 1, PAIR_HCACHE_BYTES); /* sized by embed_prepare */
  pair_hcache_init(&ws->wall_exact, 72, PAIR_HCACHE_BYTES);
  if (!ok) {
    ewdls_pair_workspace_free(ws);
    return ewdls_status_set(EWDLS_ENOMEM, "pair workspace: out of memory (L = %d)", L);
  }
  rhs_project(ws);
  *out = ws;
  return EWDLS_SUCCESS;
}

ewdls_pair_workspace *pair_workspace_alloc_ext(int L, int nth, const ewdls_twosphere_workspace *tw,
                                               int with_exact) {
  ewdls_pair_workspace *ws;
  workspace_create(L, nth, tw, with_exact, &ws);
  return ws;
}

ewdls_pair_workspace *pair_workspace_alloc_grid(int L, int nth) {
  return pair_workspace_alloc_ext(L, nth, NULL, 0);
}

int ewdls_pair_workspace_alloc(int order_L, ewdls_pair_workspace **ws) {
  if (!ws) return ewdls_status_set(EWDLS_EINVAL, "pair workspace: NULL output pointer");
  return workspace_create(order_L, default_nth(order_L), NULL, 1, ws);
}

int ewdls_pair_workspace_alloc_shared(int order_L, const ewdls_twosphere_workspace *tw,
                                      ewdls_pair_workspace **ws) {
  if (!ws) return ewdls_status_set(EWDLS_EINVAL, "pair workspace: NULL output pointer");
  if (!tw) {
    *ws = NULL;
    return ewdls_status_set(EWDLS_EINVAL, "pair workspace: NULL two-sphere tables");
  }
  return workspace_create(order_L, default_nth(order_L), tw, 1, ws);
}

int ewdls_pair_workspace_order(const ewdls_pair_workspace *ws) { return ws ? ws->L : 0; }

void ewdls_pair_options_default(ewdls_pair_options *opts) {
  opts->lubrication = EWDLS_PAIR_LUB_ALL;
  opts->wall = 1;
}

/* Project the ncol columns now in ws->fin and add them to the sector matrices Am as the
 * columns of source sphere src, harmonic (n, m), rows of target sphere tgt. */
static void project_add(ewdls_pair_workspace *ws, const pair_index *ix, gsl_matrix *const *Am, int src, int tgt,
                        int n, int m, int ncol, double *const *cp) {
  const int L = ws->L, mmax = ix->mmax;
  static const int colsec[6] = {0, 0, 1, 1, 1, 0}; /* pair_sector(c % 3, c / 3) */
  if (ws->check_leak)
    pair_project(ws, ncol, mmax, cp, NULL);
  else
    pair_project_half(ws, ncol, mmax, cp, colsec);
  for (int c = 0; c < ncol; c++) {
    const int t = c % 3, cs = c / 3, sec = pair_sector(t, cs);
    const int ns = ix->ns[sec];
    const size_t col = (size_t)src * ns + pair_index_get(ix, sec, t, n, m);
    gsl_matrix *A = Am[sec];
    for (int t2 = 0; t2 < 3; t2++)
      for (int cs2 = 0; cs2 < 2; cs2++) {
        const int sec2 = pair_sector(t2, cs2);
        for (int n2 = 1; n2 <= L; n2++)
          for (int m2 = cs2; m2 <= n2 && m2 <= mmax; m2++) {
            const double val = cp[c][pair_cidx(L, t2, cs2, n2, m2)];
            if (sec2 != sec) {
              if (ws->check_leak && fabs(val) > ws->leak) ws->leak = fabs(val);
              continue;
            }
            const size_t row = (size_t)tgt * ns + pair_index_get(ix, sec, t2, n2, m2);
            A->data[row * A->tda + col] += val;
          }
      }
  }
}

/* The nodes evaluated: every ring's half phi in [0, pi] (k <= nph/2); the others are their
 * mirror images y -> -y (mirror_node). */
static inline int half_node(const ewdls_pair_workspace *ws, int q) { return q % ws->nph <= ws->nph / 2; }

/* Solid-harmonic tables of the image of source Rs at the nodes of target sphere Rt. */
static void fill_image_tables(ewdls_pair_workspace *ws, const double Rs[3], const double Rt[3]) {
  for (int q = 0; q < ws->nnode; q++) {
    if (!half_node(ws, q)) continue;
    const double *e = ws->er + 3 * q;
    const double x[3] = {Rt[0] + e[0], Rt[1] + e[1], Rt[2] + e[2]};
    const double d[3] = {x[0] - Rs[0], x[1] - Rs[1], -x[2] - Rs[2]};
    pair_solid_table(d, ws->nmax, ws->tab_i + (size_t)q * ws->ntab);
  }
}

/* The columns at node (theta_i, -phi_k) from those at (theta_i, phi_k), 0 < k < nph/2, for
 * source and target on the mirror plane y = 0 (docs/derivations/pair.md §2, §9): a mode on
 * Theta_n^m has Theta_n^m(M d) = conj Theta_n^m(d), M = diag(1, -1, 1), so its pressure and
 * potential fields obey u(M x) = M conj u(x) and its rotlet field (a pseudo-vector) u(M x) =
 * -M conj u(x), wall images alike (the wall is mirror symmetric); with M r^ = r^', M theta^ =
 * theta^', M phi^ = -phi^' at the mirrored node, each column's (r, theta, phi) components
 * there are sg (r, theta, -phi), sg = +1 for the columns of mirror sector 0, -1 for sector 1. */
static void mirror_node(ewdls_pair_workspace *ws, int ncol, int i, int k) {
  static const double sg[6] = {1, 1, -1, -1, -1, 1}; /* columns X, Y, Z of cos, then sin */
  const int nth = ws->nth, nph = ws->nph;
  const size_t stride = (size_t)nth * nph;
  for (int c = 0; c < ncol; c++) {
    double *f = ws->fin + (size_t)(c * 3) * stride + (size_t)i * nph;
    f[nph - k] = sg[c] * f[k];
    f[stride + nph - k] = sg[c] * f[stride + k];
    f[2 * stride + nph - k] = -sg[c] * f[2 * stride + k];
  }
}

/* Add the wall image of every mode of source sphere src (at Rs), projected on the nodes of
 * target sphere tgt (at Rt), to the sector matrices Am.  Both centres on y = 0.  (The direct
 * blocks come from the axial frame, pair_axial.c; the image has no such symmetry.)  Each
 * node's columns are those of pair_mode_columns in the spherical components of
 * pair_put_node, with the same arithmetic. */
static void add_image_block(ewdls_pair_workspace *ws, const pair_index *ix, gsl_matrix *const *Am, const double *Rs,
                            const double *Rt, int src, int tgt, double *coefbuf) {
  const int L = ws->L, mmax = ix->mmax, ncoef = 6 * (L + 1) * (L + 1), nth = ws->nth, nph = ws->nph;
  /* the layout of pair_project (check_leak: full rings, mirrored) or pair_project_half */
  const int full = ws->check_leak;
  const size_t stride = full ? (size_t)nth * nph : (size_t)(nph / 2 + 1) * nth;
  fill_image_tables(ws, Rs, Rt);
  double *cp[PAIR_BATCH];
  for (int c = 0; c < PAIR_BATCH; c++) cp[c] = coefbuf + (size_t)c * ncoef;
  for (int n = 1; n <= L; n++) {
    double w[5];
    pair_lamb_weights(n, &w[0], &w[1], &w[2], &w[3], &w[4]);
    double al, be;
    pair_lamb_alpha_beta(n, &al, &be);
    for (int m = 0; m <= n && m <= mmax; m++) {
      const double s = ws->snm[n * (n + 1) / 2 + m];
      const int ncol = m == 0 ? 3 : 6;
      for (int i = 0; i < nth; i++)
        for (int k = 0; k <= nph / 2; k++) {
          const int q = i * nph + k;
          const double *e = ws->er + 3 * q, *et = ws->et + 3 * q, *ep = ws->ep + 3 * q;
          const double x[3] = {Rt[0] + e[0], Rt[1] + e[1], Rt[2] + e[2]};
          const double d[3] = {x[0] - Rs[0], x[1] - Rs[1], -x[2] - Rs[2]};
          const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          double complex U[3][3], c[3][3];
          pair_mode_image_at(ws->tab_i + (size_t)q * ws->ntab, d, r2, x[2], n, m, al, be, U);
          pair_mode_columns((const double complex(*)[3])U, s, w, c);
          double *f = ws->fin + (full ? (size_t)i * nph + k : (size_t)k * nth + i);
          for (int col = 0; col < ncol; col++, f += 3 * stride) {
            double v[3];
            for (int j = 0; j < 3; j++) v[j] = col < 3 ? creal(c[col][j]) : cimag(c[col - 3][j]);
            f[0] = v[0] * e[0] + v[1] * e[1] + v[2] * e[2];
            f[stride] = v[0] * et[0] + v[1] * et[1] + v[2] * et[2];
            f[2 * stride] = v[0] * ep[0] + v[1] * ep[1] + v[2] * ep[2];
          }
          if (full && k > 0 && k < nph / 2) mirror_node(ws, ncol, i, k);
        }
      project_add(ws, ix, Am, src, tgt, n, m, ncol, cp);
    }
  }
}

/* ---- per-height blocks ----
 * The wall image of a sphere on itself depends on its height only (translation
 * invariance along the wall); it is computed at the canonical position (0, 0, z), so
 * that the block is a function of z, L and the grid alone and a cached copy is
 * bitwise the block a fresh evaluation gives (results never depend on which
 * configurations a workspace solved before: the generator's output stays independent
 * of threads and ranks).  The cache keeps the PAIR_HCACHE most recently used heights;
 * a configuration needs two, and the generator's work lists visit one height group
 * (about 70 configurations) after another. */
double *pair_hcache_find(pair_hcache *c, double z) {
  for (int i = 0; i < c->n; i++)
    if (c->z[i] == z) {
      c->stamp[i] = ++c->clock;
      c->hits++;
      return c->data + (size_t)i * c->size;
    }
  return NULL;
}

double *pair_hcache_slot(pair_hcache *c, double z) {
  int i = c->n;
  if (c->n < c->cap) {
    if (!c->data) {
      c->data = malloc((size_t)c->cap * c->size * sizeof(double));
      if (!c->data) return NULL;
    }
    c->n++;
  } else {
    i = 0;
    for (int k = 1; k < c->n; k++)
      if (c->stamp[k] < c->stamp[i]) i = k;
  }
  c->z[i] = z;
  c->stamp[i] = ++c->clock;
  c->misses++;
  return c->data + (size_t)i * c->size;
}

void pair_hcache_init(pair_hcache *c, size_t size, size_t max_bytes) {
  memset(c, 0, sizeof *c);
  c->size = size;
  size_t cap = max_bytes / (size * sizeof(double) + 1);
  c->cap = cap > PAIR_HCACHE ? PAIR_HCACHE : cap < 2 ? 2 : (int)cap;
}

void pair_hcache_free(pair_hcache *c) {
  free(c->data);
  c->data = NULL;
  c->n = 0;
}

/* Self-image block of a sphere at height z: sector s occupies ns[s]^2 doubles
 * (row-major), sector 1 after sector 0. */
static double *self_image_block(ewdls_pair_workspace *ws, double z) {
  pair_hcache *c = &ws->self_img;
  double *b = ws->check_leak ? NULL : pair_hcache_find(c, z);
  if (b) return b;
  b = ws->check_leak ? ws->self_scratch : pair_hcache_slot(c, z);
  if (!b) return NULL;
  const size_t n0 = (size_t)ws->full.ns[0];
  double *const K[2] = {b, b + n0 * n0};
  pair_axial_block(ws, &ws->full, 0.0, z, K); /* axisymmetric about the vertical: pair_axial.c */
  return b;
}

/* Motions of each sector: generalized index 0..5 = Ux, Uy, Uz, Omx, Omy, Omz. */
static const int sector_motion[2][3] = {{0, 2, 4}, {1, 3, 5}};

/* Assemble (I + K) of the chosen geometry in the sector matrices Av and the right-hand
 * sides (rigid motions) in Bv.  The direct blocks come from the axial frame (pair_axial.c),
 * rotated into the laboratory frame unless the line of centres is the z axis. */
static int assemble(ewdls_pair_workspace *ws, const pair_index *ix, int nsph, const double R[2][3], int wall,
                    gsl_matrix_view Av[2], gsl_matrix_view Bv[2]) {
  const int L = ws->L, mmax = ix->mmax, ncoef = 6 * (L + 1) * (L + 1);
  double *coefbuf = ws->coefbuf;
  for (int sec = 0; sec < 2; sec++) {
    const size_t n = (size_t)nsph * ix->ns[sec];
    /* Work on contiguous storage: reuse the leading n*n doubles of A with tda = n. */
    Av[sec] = gsl_matrix_view_array(ws->A[sec]->data, n, n);
    Bv[sec] = gsl_matrix_view_array(ws->B[sec]->data, n, (size_t)3 * nsph);
    gsl_matrix_set_identity(&Av[sec].matrix);
    gsl_matrix_set_zero(&Bv[sec].matrix);
  }
  gsl_matrix *Am[2] = {&Av[0].matrix, &Av[1].matrix};
  if (nsph == 2) {
    /* the line of centres e = (R2 - R1)/s lies in the xz-plane (sphere 2 at (rho, 0, z2)) */
    const double d[3] = {R[1][0] - R[0][0], R[1][1] - R[0][1], R[1][2] - R[0][2]};
    const double sdist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const int rotate = !(d[0] == 0.0 && d[1] == 0.0 && d[2] > 0.0);
    if (rotate && ix != &ws->full)
      return ewdls_status_set(EWDLS_EINVAL, "pair solve: a rotated direct block needs every order m");
    if (rotate) pair_rotation_build(ws, d[2] / sdist, d[0] / sdist);
    for (int src = 0; src < 2; src++) {
      pair_axial_block(ws, ix, src == 0 ? sdist : -sdist, 0.0, ws->axial_K);
      pair_axial_add(ws, ix, ws->axial_K, rotate, Am, src, 1 - src);
    }
  }
  if (wall)
    for (int src = 0; src < nsph; src++)
      for (int tgt = 0; tgt < nsph; tgt++) {
        if (src != tgt) {
          add_image_block(ws, ix, Am, R[src], R[tgt], src, tgt, coefbuf);
          continue;
        }
        /* the wall image of a sphere on itself: axisymmetric about the vertical through it
         * (pair_axial.c), per height (self_image_block) with every order m */
        if (ix != &ws->full) {
          pair_axial_block(ws, ix, 0.0, R[src][2], ws->axial_K);
          pair_axial_add(ws, ix, ws->axial_K, 0, Am, src, tgt);
          continue;
        }
        double *b = self_image_block(ws, R[src][2]);
        if (!b) return ewdls_status_set(EWDLS_ENOMEM, "pair solve: out of memory (height cache)");
        double *const K[2] = {b, b + (size_t)ix->ns[0] * ix->ns[0]};
        pair_axial_add(ws, ix, K, 0, Am, src, tgt);
      }
  /* right-hand sides: rigid motions projected on each sphere (ws->rhs, once per workspace) */
  {
    const double *cp[6];
    for (int g = 0; g < 6; g++) cp[g] = ws->rhs + (size_t)g * ncoef;
    for (int sec = 0; sec < 2; sec++) {
      const int ns = ix->ns[sec];
      gsl_matrix *B = &Bv[sec].matrix;
      for (int j = 0; j < nsph; j++)
        for (int a = 0; a < 3; a++) {
          const int g = sector_motion[sec][a];
          for (int t = 0; t < 3; t++) {
            const int cs = t == PAIR_Z ? 1 - sec : sec;
            for (int n = 1; n <= L; n++)
              for (int m = cs; m <= n && m <= mmax; m++)
                gsl_matrix_set(B, (size_t)j * ns + pair_index_get(ix, sec, t, n, m), (size_t)(3 * j + a),
                               cp[g][pair_cidx(L, t, cs, n, m)]);
          }
        }
    }
  }
  return EWDLS_SUCCESS;
}

/* B := A^{-1} B (A square, contiguous row-major; B n x nrhs with its tda), A overwritten;
 * L the system's order (messages).  GSL's LU on the CBLAS (OpenBLAS when linked).  LAPACK's
 * blocked dgetrf/dgetrs (OpenBLAS) was tried (commit a85e7bc): on the row-major A it factors
 * A^T, and the rounding noise of the far samples' order steps grew about sixfold (mean |step|
 * of mu11_xx at z1 = 201: 4.4-4.7e-16 against 0.8-7.6e-17, build/bench/bench_self_floor),
 * which the far weights (~ s^3) of the self part turned into doubled stored estimates at gap 200
 * (docs/hydrodynamics.md "Convergence and cost"). */
static int dense_solve(size_t *perm, gsl_matrix *A, gsl_matrix *B, int L) {
  gsl_permutation pv = {A->size1, perm};
  int signum;
  gsl_permutation_init(&pv);
  if (EWDLS_GSL(gsl_linalg_LU_decomp(A, &pv, &signum)))
    return ewdls_status_set(EWDLS_EFAILED, "pair solve: LU decomposition failed");
  for (size_t i = 0; i < A->size1; i++)
    if (A->data[i * A->tda + i] == 0.0) /* what gsl_linalg_LU_svx refuses */
      return ewdls_status_set(EWDLS_EFAILED, "pair solve: singular multipole system (L = %d)", L);
  /* all right-hand sides at once: B := P B, then L and U by two triangular solves
   * (level-3 BLAS instead of one pair of level-2 solves per column) */
  for (size_t c = 0; c < B->size2; c++) {
    gsl_vector_view col = gsl_matrix_column(B, c);
    if (EWDLS_GSL(gsl_permute_vector(&pv, &col.vector)))
      return ewdls_status_set(EWDLS_EFAILED, "pair solve: row permutation failed");
  }
  if (EWDLS_GSL(gsl_blas_dtrsm(CblasLeft, CblasLower, CblasNoTrans, CblasUnit, 1.0, A, B)) ||
      EWDLS_GSL(gsl_blas_dtrsm(CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, 1.0, A, B)))
    return ewdls_status_set(EWDLS_EFAILED, "pair solve: triangular solve failed (L = %d)", L);
  return EWDLS_SUCCESS;
}

/* The friction (units 6 pi eta a^k) from the solved coefficients x (rows: nsph sphere blocks
 * of ix->ns[sec] unknowns; column a < ncol: motion sector_motion[sec][a % 3] of sphere a / 3,
 * row-major with tda): the rows of zeta of the forces and torques of sector sec, columns
 * 6 (a / 3) + motion. */
static void extract_friction(const pair_index *ix, int sec, int nsph, const double *x, size_t tda, int ncol,
                             double zeta[12][12]) {
  const int ns = ix->ns[sec];
  const double k = sqrt(3.0 / (4.0 * M_PI)), f6 = 1.0 / (6.0 * M_PI);
  for (int j = 0; j < nsph; j++)
    for (int a = 0; a < ncol; a++) {
      const int gcol = 6 * (a / 3) + sector_motion[sec][a % 3];
      const size_t o = (size_t)j * ns;
#define COEF(t, cs, n, m) x[(o + pair_index_get(ix, sec, (t), (n), (m))) * tda + a]
      double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
      if (sec == 0) {
        const double q10 = 3.0 * COEF(PAIR_X, 0, 1, 0) + COEF(PAIR_Y, 0, 1, 0);
        const double q11 = 3.0 * COEF(PAIR_X, 0, 1, 1) + COEF(PAIR_Y, 0, 1, 1);
        F[0] = 2.0 * M_PI * k * q11;
        F[2] = -2.0 * M_PI * k * q10;
        T[1] = 4.0 * M_PI * k * COEF(PAIR_Z, 1, 1, 1);
      } else {
        const double q11 = 3.0 * COEF(PAIR_X, 1, 1, 1) + COEF(PAIR_Y, 1, 1, 1);
        F[1] = 2.0 * M_PI * k * q11;
        T[0] = 4.0 * M_PI * k * COEF(PAIR_Z, 0, 1, 1);
        T[2] = -4.0 * M_PI * k * COEF(PAIR_Z, 0, 1, 0);
      }
#undef COEF
      for (int c = 0; c < 3; c++) {
        zeta[6 * j + c][gcol] = -F[c] * f6;
        zeta[6 * j + 3 + c][gcol] = -T[c] * f6;
      }
    }
}

/* Solve (I + K) c = b by LU and extract the friction (units 6 pi eta a^k). */
static int solve_system(ewdls_pair_workspace *ws, const pair_index *ix, int nsph, gsl_matrix_view Av[2],
                        gsl_matrix_view Bv[2], double zeta[12][12]) {
  memset(zeta, 0, 144 * sizeof(double));
  for (int sec = 0; sec < 2; sec++) {
    gsl_matrix *A = &Av[sec].matrix, *B = &Bv[sec].matrix;
    int st = dense_solve(ws->perm[sec]->data, A, B, ix->L);
    if (st) return st;
    extract_friction(ix, sec, nsph, B->data, B->tda, 3 * nsph, zeta);
  }
  return EWDLS_SUCCESS;
}


static int solve_geometry(ewdls_pair_workspace *ws, const pair_index *ix, int nsph, const double R[2][3],
                          int wall, double zeta[12][12]) {
  gsl_matrix_view Av[2], Bv[2];
  int s = assemble(ws, ix, nsph, R, wall, Av, Bv);
  return s ? s : solve_system(ws, ix, nsph, Av, Bv, zeta);
}

/* ---- the embedded lower order ----
 * Ordered by sphere, then type, degree and order, the unknowns of degree n <= Llow and
 * the rows that project onto the harmonics of degree <= Llow form a sub-system of
 * (I + K) c = b: the Galerkin truncation of the same boundary-value problem at order
 * Llow, with the order-L surface grid (docs/hydrodynamics.md "Embedded lower order").
 * Gathered before the in-place LU of the order-L system, it costs one small LU and no
 * field evaluation: the truncation-error estimate of the generator (order L against a
 * lower one) without a second assembly. */
static int embed_prepare(ewdls_pair_workspace *ws, int Llow) {
  if (Llow < 1 || Llow >= ws->L)
    return ewdls_status_set(EWDLS_EINVAL, "pair solve: embedded order %d outside [1, %d)", Llow, ws->L);
  if (ws->Llow == Llow) return EWDLS_SUCCESS;
  free(ws->sub.idx);
  free(ws->sub_axi.idx);
  ws->sub.idx = ws->sub_axi.idx = NULL;
  ws->Llow = 0;
  pair_hcache_free(&ws->one_sol_low); /* its entries belong to the previous Llow */
  int s;
  if ((s = index_init(&ws->sub, Llow, Llow)) || (s = index_init(&ws->sub_axi, Llow, 1))) return s;
  pair_hcache_init(&ws->one_sol_low, 3 * (size_t)(ws->sub.ns[0] + ws->sub.ns[1]), PAIR_HCACHE_BYTES);
  for (int sec = 0; sec < 2; sec++) {
    gsl_matrix **m[2] = {&ws->As[sec], &ws->Bs[sec]};
    const size_t n = 2 * (size_t)ws->sub.ns[sec];
    for (int k = 0; k < 2; k++) {
      if (*m[k]) gsl_matrix_free(*m[k]);
      *m[k] = EWDLS_GSL_ALLOC(gsl_matrix_alloc(n, k % 2 ? 6 : n));
      if (!*m[k]) return ewdls_status_set(EWDLS_ENOMEM, "pair solve: out of memory (embedded order %d)", Llow);
    }
  }
  ws->Llow = Llow;
  return EWDLS_SUCCESS;
}

/* The sub-system of index sx (degree <= sx->L) of the assembled system Av, Bv of index
 * ix, into the storage As, Bs (contiguous, like assemble's views). */
static void embed_gather(const pair_index *ix, const pair_index *sx, int nsph, const gsl_matrix_view Av[2],
                         const gsl_matrix_view Bv[2], gsl_matrix *const As[2], gsl_matrix *const Bs[2],
                         gsl_matrix_view Asv[2], gsl_matrix_view Bsv[2]) {
  for (int sec = 0; sec < 2; sec++) {
    const size_t ns = (size_t)ix->ns[sec], nss = (size_t)sx->ns[sec], n = (size_t)nsph * nss;
    int map[2 * 3 * (EWDLS_PAIR_ORDER_MAX + 1) * (EWDLS_PAIR_ORDER_MAX + 1) / 2];
    for (int t = 0; t < 3; t++) {
      const int cs = t == PAIR_Z ? 1 - sec : sec;
      for (int nn = 1; nn <= sx->L; nn++)
        for (int m = cs; m <= nn && m <= sx->mmax; m++) map[pair_index_get(sx, sec, t, nn, m)] = pair_index_get(ix, sec, t, nn, m);
    }
    Asv[sec] = gsl_matrix_view_array(As[sec]->data, n, n);
    Bsv[sec] = gsl_matrix_view_array(Bs[sec]->data, n, (size_t)3 * nsph);
    const gsl_matrix *A = &Av[sec].matrix, *B = &Bv[sec].matrix;
    gsl_matrix *S = &Asv[sec].matrix, *T = &Bsv[sec].matrix;
    for (size_t r = 0; r < n; r++) {
      const size_t fr = (r / nss) * ns + (size_t)map[r % nss];
      for (size_t c = 0; c < n; c++) S->data[r * S->tda + c] = A->data[fr * A->tda + (c / nss) * ns + (size_t)map[c % nss]];
      for (size_t c = 0; c < B->size2; c++) T->data[r * T->tda + c] = B->data[fr * B->tda + c];
    }
  }
}

/* zeta = Rb zl Rb^T blockwise, Rb the rotation about y taking the local z to the line of
 * centres of sphere 2 at (rho, 0, z2) seen from sphere 1 at (0, 0, z1). */
static void rotate_friction(double z1, double z2, double rho, const double zl[12][12], double zeta[12][12]) {
  const double dz = z2 - z1, s = hypot(rho, dz);
  const double sg = rho / s, cg = dz / s;
  const double Rot[3][3] = {{cg, 0, sg}, {0, 1, 0}, {-sg, 0, cg}};
  for (int bi = 0; bi < 4; bi++)
    for (int bj = 0; bj < 4; bj++)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          double v = 0;
          for (int c = 0; c < 3; c++)
            for (int d = 0; d < 3; d++) v += Rot[a][c] * zl[3 * bi + c][3 * bj + d] * Rot[b][d];
          zeta[3 * bi + a][3 * bj + b] = v;
        }
}

/* Two spheres without the wall, solved on the line of centres (local z' = e, rotation
 * about y, det +1), where only m <= 1 is excited, then rotated back; zeta_low non-NULL:
 * also its embedded order ws->Llow (prepared by the caller). */
static int free_pair(ewdls_pair_workspace *ws, double z1, double z2, double rho, double zeta[12][12],
                     double zeta_low[12][12]) {
  const double Rl[2][3] = {{0, 0, 0}, {0, 0, hypot(rho, z2 - z1)}};
  gsl_matrix_view Av[2], Bv[2], Asv[2], Bsv[2];
  double zl[12][12], zll[12][12];
  int s = assemble(ws, &ws->axi, 2, Rl, 0, Av, Bv);
  if (!s && zeta_low) embed_gather(&ws->axi, &ws->sub_axi, 2, Av, Bv, ws->As, ws->Bs, Asv, Bsv);
  if (!s) s = solve_system(ws, &ws->axi, 2, Av, Bv, zl);
  if (!s && zeta_low) s = solve_system(ws, &ws->sub_axi, 2, Asv, Bsv, zll);
  if (s) return s;
  rotate_friction(z1, z2, rho, (const double(*)[12])zl, zeta);
  if (zeta_low) rotate_friction(z1, z2, rho, (const double(*)[12])zll, zeta_low);
  return EWDLS_SUCCESS;
}

int pair_friction_free(ewdls_pair_workspace *ws, double z1, double z2, double rho, int Llow, double zeta[12][12],
                       double zeta_low[12][12]) {
  int s = zeta_low ? embed_prepare(ws, Llow) : EWDLS_SUCCESS;
  return s ? s : free_pair(ws, z1, z2, rho, zeta, zeta_low);
}

int pair_friction_wall_and_free(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                                double zeta_wall[12][12], double zeta_free[12][12]) {
  int s = pair_friction_raw(ws, PAIR_GEOM_TWO_WALL, z1, z2, rho, zeta_wall);
  return s ? s : free_pair(ws, z1, z2, rho, zeta_free, NULL);
}

/* ---- the neighbour's part (pair_friction_split; docs/derivations/pair.md §10) ----
 * Ordered by sphere, a sector of the assembled system is
 *   [ D1  C12 ] [x1]   [b1  0 ]
 *   [ C21 D2  ] [x2] = [0   b2],   D_j = I + (self image of sphere j), b_j its rigid motions,
 * and X0 = diag(D1^{-1} b1, D2^{-1} b2) solves it without the couplings C.  The remainder
 * dX = X - X0 solves the same system with the right-hand sides -C X0 (the diagonal
 * residuals b_j - D_j x0_j, pure rounding, left out), and its friction is the neighbour's
 * part dzeta.  Solved this way dzeta is accurate relative to itself: a subtraction of the
 * one-sphere friction from the pair's would leave ~1e-16 of the O(1) friction, which the
 * self part's far weights (~ s^3, up to 3e9) turn into its error floor at the largest gaps.
 * D_j depends on z_j alone, so x0_j is kept by height (ws->one_sol, ws->one_sol_low). */

/* x0 = D^{-1} b of sphere j (block j of the assembled sector matrices Av, Bv with ns
 * unknowns per sphere), into x (ns x 3, row-major). */
static int one_solution(ewdls_pair_workspace *ws, const gsl_matrix *A, const gsl_matrix *B, size_t ns, int j,
                        int L, double *x) {
  gsl_matrix_view D = gsl_matrix_view_array(ws->one_A, ns, ns);
  gsl_matrix_view X = gsl_matrix_view_array(x, ns, 3);
  const size_t o = (size_t)j * ns;
  for (size_t r = 0; r < ns; r++) {
    memcpy(ws->one_A + r * ns, A->data + (o + r) * A->tda + o, ns * sizeof(double));
    memcpy(x + 3 * r, B->data + (o + r) * B->tda + 3 * (size_t)j, 3 * sizeof(double));
  }
  return dense_solve(ws->one_perm, &D.matrix, &X.matrix, L);
}

/* The right-hand sides -C X0 in place of Bv (two spheres) and the one-sphere frictions
 * into one (NULL: not wanted), for the system of index ix with its one-sphere solutions
 * from cache c (NULL: no wall, D_j = I exactly and x0_j = b_j). */
static int split_rhs(ewdls_pair_workspace *ws, const pair_index *ix, pair_hcache *c, const double z[2],
                     gsl_matrix_view Av[2], gsl_matrix_view Bv[2], double one[12][12]) {
  double *x0[2];
  const size_t nsec0 = (size_t)ix->ns[0];
  for (int j = 0; j < 2; j++) {
    x0[j] = c ? pair_hcache_find(c, z[j]) : NULL;
    if (x0[j]) continue;
    double *slot = c ? pair_hcache_slot(c, z[j]) : ws->one_x + (size_t)j * 3 * (nsec0 + (size_t)ix->ns[1]);
    if (!slot) return ewdls_status_set(EWDLS_ENOMEM, "pair solve: out of memory (height cache)");
    for (int sec = 0; sec < 2; sec++) {
      const size_t ns = (size_t)ix->ns[sec];
      double *x = slot + (sec ? 3 * nsec0 : 0);
      int s;
      if (c) {
        if ((s = one_solution(ws, &Av[sec].matrix, &Bv[sec].matrix, ns, j, ix->L, x))) return s;
      } else {
        const gsl_matrix *B = &Bv[sec].matrix;
        for (size_t r = 0; r < ns; r++) memcpy(x + 3 * r, B->data + (j * ns + r) * B->tda + 3 * (size_t)j, 3 * sizeof(double));
      }
    }
    x0[j] = slot;
  }
  if (one) memset(one, 0, 144 * sizeof(double));
  for (int sec = 0; sec < 2; sec++) {
    const size_t ns = (size_t)ix->ns[sec];
    gsl_matrix *A = &Av[sec].matrix, *B = &Bv[sec].matrix;
    gsl_matrix_set_zero(B);
    for (int j = 0; j < 2; j++) {
      const double *x = x0[j] + (sec ? 3 * nsec0 : 0);
      if (one) {
        double blk[12][12];
        memset(blk, 0, sizeof blk);
        extract_friction(ix, sec, 1, x, 3, 3, blk);
        for (int r = 0; r < 6; r++)
          for (int q = 0; q < 6; q++) one[6 * j + r][6 * j + q] += blk[r][q];
      }
      /* rows of the other sphere k, columns of sphere j's motions: -C_kj x0_j */
      const int k = 1 - j;
      gsl_matrix_const_view X = gsl_matrix_const_view_array(x, ns, 3);
      gsl_matrix_view Ckj = gsl_matrix_submatrix(A, (size_t)k * ns, (size_t)j * ns, ns, ns);
      gsl_matrix_view Bk = gsl_matrix_submatrix(B, (size_t)k * ns, 3 * (size_t)j, ns, 3);
      if (EWDLS_GSL(gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, -1.0, &Ckj.matrix, &X.matrix, 0.0, &Bk.matrix)))
        return ewdls_status_set(EWDLS_EFAILED, "pair solve: coupling product failed");
    }
  }
  return EWDLS_SUCCESS;
}

int pair_friction_split(ewdls_pair_workspace *ws, int wall, double z1, double z2, double rho, int Llow,
                        double dzeta[12][12], double one[12][12], double dzeta_low[12][12], double one_low[12][12]) {
  int s;
  if ((Llow || one) && !wall)
    return ewdls_status_set(EWDLS_EINVAL, "pair solve: the embedded order and the one-sphere frictions need the wall");
  if (Llow && !dzeta_low) return ewdls_status_set(EWDLS_EINVAL, "pair solve: the embedded order needs its output");
  if (Llow && (s = embed_prepare(ws, Llow))) return s;
  gsl_matrix_view Av[2], Bv[2], Asv[2], Bsv[2];
  const double z[2] = {z1, z2};
  if (!wall) {
    /* on the line of centres (m <= 1), then rotated as free_pair */
    const double Rl[2][3] = {{0, 0, 0}, {0, 0, hypot(rho, z2 - z1)}};
    double dl[12][12];
    if ((s = assemble(ws, &ws->axi, 2, Rl, 0, Av, Bv)) || (s = split_rhs(ws, &ws->axi, NULL, z, Av, Bv, NULL)) ||
        (s = solve_system(ws, &ws->axi, 2, Av, Bv, dl)))
      return s;
    rotate_friction(z1, z2, rho, (const double(*)[12])dl, dzeta);
    return EWDLS_SUCCESS;
  }
  const double R[2][3] = {{0, 0, z1}, {rho, 0, z2}};
  if ((s = assemble(ws, &ws->full, 2, R, 1, Av, Bv))) return s;
  if (Llow) embed_gather(&ws->full, &ws->sub, 2, Av, Bv, ws->As, ws->Bs, Asv, Bsv);
  if ((s = split_rhs(ws, &ws->full, &ws->one_sol, z, Av, Bv, one)) || (s = solve_system(ws, &ws->full, 2, Av, Bv, dzeta)))
    return s;
  if (Llow &&
      ((s = split_rhs(ws, &ws->sub, &ws->one_sol_low, z, Asv, Bsv, one_low)) || (s = solve_system(ws, &ws->sub, 2, Asv, Bsv, dzeta_low))))
    return s;
  return EWDLS_SUCCESS;
}

int pair_friction_raw(ewdls_pair_workspace *ws, pair_geom geom, double z1, double z2, double rho,
                      double zeta[12][12]) {
  double R[2][3] = {{0, 0, z1}, {rho, 0, z2}};
  switch (geom) {
    case PAIR_GEOM_TWO_WALL:
      return solve_geometry(ws, &ws->full, 2, (const double(*)[3])R, 1, zeta);
    case PAIR_GEOM_ONE_WALL:
      return solve_geometry(ws, &ws->axi, 1, (const double(*)[3])R, 1, zeta);
    case PAIR_GEOM_ONE_FREE:
      return solve_geometry(ws, &ws->full, 1, (const double(*)[3])R, 0, zeta);
    case PAIR_GEOM_TWO_FREE_LAB:
      return solve_geometry(ws, &ws->full, 2, (const double(*)[3])R, 0, zeta);
    case PAIR_GEOM_TWO_FREE:
      return free_pair(ws, z1, z2, rho, zeta, NULL);
  }
  return ewdls_status_set(EWDLS_EINVAL, "pair solve: unknown geometry %d", (int)geom);
}

int ewdls_pair_friction_one_wall(ewdls_pair_workspace *ws, double z, double zeta[6][6]) {
  if (!ws) return ewdls_status_set(EWDLS_EINVAL, "pair: NULL workspace");
  int s = ewdls_config_check_height("z", z);
  if (s) return s;
  double zz[12][12];
  if ((s = pair_friction_raw(ws, PAIR_GEOM_ONE_WALL, z, z, 0.0, zz))) return s;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) zeta[i][j] = zz[i][j];
  return EWDLS_SUCCESS;
}
