/* pair_internal.h: internals of the two-sphere-plus-wall multipole solver
 * (ewdls_pair.h).  Not installed; shared by src/mobility/pair_*.c and the tests.
 *
 * Units: lengths in units of the sphere radius a (a = 1), viscosity eta = 1,
 * so forces are in units eta a U and friction coefficients come out in units
 * 6 pi eta a^k after division by 6 pi.  Derivations: docs/derivations/pair.md.
 *
 * Conventions
 *  - Irregular solid harmonics (docs/derivations/pair.md §1, Condon-Shortley phase)
 *      Theta_n^m(r) = (n-m)! r^{-n-1} P_n^m(cos th) e^{i m ph},
 *    Theta_n^{-m} = (-1)^m conj(Theta_n^m).  Stored for m >= 0 in a table
 *    T[n(n+1)/2 + m], n = 0..nmax.
 *  - Real orthonormal surface harmonics h_{nm}^c = c_m Nbar_nm P_n^m cos m ph,
 *    h_{nm}^s = c_m Nbar_nm P_n^m sin m ph, c_0 = 1, c_m = sqrt 2,
 *    Nbar_nm = sqrt((2n+1)/(4 pi) (n-m)!/(n+m)!).
 *  - Lamb coefficients of a sphere: for each real harmonic (n, m, cs) the three
 *    numbers (X, Y, Z) of the surface velocity the sphere's own field has on its
 *    surface (Happel & Brenner 1965, sec. 3.2, eqs. 3-2.41..3-2.45; docs/derivations/pair.md §3-4):
 *      r.V = sum X h,  -r div V = sum Y h,  r.curl V = sum Z h  (r-independent
 *    extension of V).
 *  - Mirror sectors (y -> -y): sector 0 holds X, Y of cos and Z of sin
 *    harmonics; sector 1 holds X, Y of sin and Z of cos harmonics.
 */
#ifndef EWDLS_PAIR_INTERNAL_H
#define EWDLS_PAIR_INTERNAL_H

#include <complex.h>
#include <fftw3.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>

#include "ewdls_pair.h"
#include "ewdls_twosphere.h"

/* Highest order accepted by ewdls_pair_workspace_alloc (r^{-n-1} at the image
 * distance 2e7 a of the large-height limit stays above the double underflow
 * threshold for n <= L + 2 <= 42). */
#define PAIR_LMAX 40

/* Which problem a solve treats. */
typedef enum {
  PAIR_GEOM_TWO_WALL = 0, /* two spheres above the wall (general) */
  PAIR_GEOM_TWO_FREE = 1, /* two spheres, no wall (solved on the line of centres) */
  PAIR_GEOM_ONE_WALL = 2, /* one sphere above the wall */
  PAIR_GEOM_ONE_FREE = 3, /* one sphere in unbounded fluid (Stokes drag: a test) */
  PAIR_GEOM_TWO_FREE_LAB = 4 /* two spheres, no wall, in the lab frame of TWO_WALL (full index,
                                rotated direct blocks): TWO_FREE to rounding, a test of the
                                rotation (docs/derivations/pair.md §9) */
} pair_geom;

enum { PAIR_X = 0, PAIR_Y = 1, PAIR_Z = 2 };

/* Index tables of the unknowns of one sphere, for harmonics with m <= mmax. */
typedef struct {
  int L;      /* highest degree n of the unknowns */
  int mmax;
  int ns[2];  /* unknowns per sphere in sector 0 and 1 */
  int *idx;   /* idx[((sec*3 + t)*(L+1) + n)*(L+1) + m]: position in the sphere block, -1 if absent */
} pair_index;

/* Position of unknown (type t, degree n, order m) of sector sec in a sphere block, -1 if absent. */
static inline int pair_index_get(const pair_index *ix, int sec, int t, int n, int m) {
  const int L = ix->L;
  return ix->idx[((sec * 3 + t) * (L + 1) + n) * (L + 1) + m];
}

/* Blocks that depend on one sphere's height only, kept for the most recently used
 * heights (pair_solve.c: the self-image blocks; pair_mobility.c: the sphere-wall
 * lubrication corrections).  Keys match bitwise; a cached block is bitwise the one
 * a fresh evaluation gives, so results do not depend on the order of calls. */
#define PAIR_HCACHE 64
/* Memory bound per cache (bytes): 64 heights of the L = 8 self-image blocks take 15 MB,
 * at L = 24 two heights fit. */
#define PAIR_HCACHE_BYTES ((size_t)32 << 20)
typedef struct {
  size_t size;          /* doubles per entry */
  int cap, n;           /* entries allowed (2..PAIR_HCACHE), in use */
  double z[PAIR_HCACHE];
  unsigned long stamp[PAIR_HCACHE], clock;
  unsigned long hits, misses; /* statistics (tests, benchmarks) */
  double *data;         /* cap * size doubles, allocated on first use */
} pair_hcache;

struct ewdls_pair_workspace {
  int L;       /* multipole order */
  int nmax;    /* L + 2: highest solid-harmonic degree needed (image second derivatives) */
  int ntab;    /* (nmax+1)(nmax+2)/2 table entries per point */
  int nth, nph, nnode;
  double *xth, *wth, *sth; /* Gauss-Legendre nodes cos(theta), weights, sin(theta) */
  double *cph, *sph;       /* cos, sin of phi_k = 2 pi k / nph */
  double *trig;            /* cos(m phi_k), sin(m phi_k) at [2 (m nph + k)], [.. + 1], m = 0..L */
  double *er, *et, *ep;    /* unit vectors r^, theta^, phi^ at node (i*nph + k), 3 each */
  /* normalized Legendre Nbar P_n^m(x_i), d/dtheta, m P / sin(theta): [(n(n+1)/2+m)*nth + i] */
  double *Pb, *dPb, *mPs;
  double *snm;             /* c_m Nbar_nm / (n-m)!: real harmonic = snm * Re/Im Theta_n^m */
  /* FFT batch: up to PAIR_BATCH columns x 3 components x nth rings of nph points */
  int batch;
  double *fin;
  fftw_complex *fout;
  fftw_plan plan;
  fftw_plan plan_half;     /* the same transform of the batch's first half (3 columns: m = 0 images) */
  /* The ring sums of pair_project_half: [(0 cos, 1 sin) * (nph/2 + 1) + k] * width + m, width
   * L + 1 padded to a multiple of 4 (pair_transform.c) */
  double *dft;
  double complex *tab_d, *tab_i; /* solid-harmonic tables at the nodes: direct, image */
  pair_index full, axi;
  /* The embedded lower order (pair_friction_split, pair_friction_free): Llow (0: none prepared), the
   * index of its unknowns (degree <= Llow) and the storage of its sub-system (two
   * spheres with the wall, then the free pair); allocated on first use. */
  int Llow;
  pair_index sub, sub_axi;
  gsl_matrix *As[2], *Bs[2];
  gsl_matrix *A[2];
  gsl_matrix *B[2];
  gsl_permutation *perm[2];
  double *coefbuf;           /* PAIR_BATCH projected columns */
  double *rhs;               /* the six rigid motions projected (pair_solve.c rhs_project) */
  /* The direct blocks (pair_axial.c): the rotation W^n of the current configuration, one
   * block in the axial frame per sector and the scratch of its rotation. */
  double *rot;
  double *axial_K[2], *axial_tmp;
  double *self_scratch;      /* one self-image block, when check_leak bypasses the cache */
  pair_hcache self_img;      /* self-image blocks by height (full index, both sectors) */
  /* One sphere's solution X0 = D^{-1} b of its own system (D = I + self image, b the rigid
   * motions; pair_solve.c "The neighbour's part") by height: full index, and sub index at
   * the embedded order ws->Llow (dropped on a change of Llow). */
  pair_hcache one_sol, one_sol_low;
  double *one_A;             /* scratch: one sphere's D (largest sector), LU in place */
  size_t *one_perm;          /* its row permutation */
  double *one_x;             /* both spheres' X0 when not cached (no wall: X0 = b) */
  pair_hcache wall_exact;    /* exact one-sphere friction and its inverse [2][6][6] by height (pair_mobility.c) */
  const ewdls_twosphere_workspace *tw; /* exact two-sphere functions (lubrication correction) */
  ewdls_twosphere_workspace *tw_own;   /* tw when this workspace allocated it (freed with it) */
  int check_leak; /* 1: project every column on both sectors and record the leak (tests) */
  double leak;    /* largest coefficient found in the wrong mirror sector (diagnostic) */
};

/* ---- pair_harmonics.c ---- */
/* Table T[n(n+1)/2+m] of Theta_n^m(d), n = 0..nmax, 0 <= m <= n.  d != 0. */
void pair_solid_table(const double d[3], int nmax, double complex *T);
/* Theta_n^m for any integer m from a table (0 when |m| > n or n > nmax). */
static inline double complex pair_theta(const double complex *T, int nmax, int n, int m) {
  if (n > nmax || n < 0) return 0.0;
  if (m >= 0) return m > n ? 0.0 : T[n * (n + 1) / 2 + m];
  if (-m > n) return 0.0;
  const double complex c = conj(T[n * (n + 1) / 2 - m]);
  return (m & 1) ? -c : c;
}
/* grad Theta_n^m from the ladders (docs/derivations/pair.md §1): needs n + 1 <= nmax.
 * d_x = (D+ + D-)/2, d_y = (D+ - D-)/(2i), D+ Theta_n^m = Theta_{n+1}^{m+1},
 * D- Theta_n^m = -Theta_{n+1}^{m-1}, d_z Theta_n^m = -Theta_{n+1}^m. */
static inline void pair_grad_theta(const double complex *T, int nmax, int n, int m, double complex g[3]) {
  const double complex up = pair_theta(T, nmax, n + 1, m + 1);
  const double complex dn = pair_theta(T, nmax, n + 1, m - 1);
  g[0] = 0.5 * (up - dn);
  g[1] = -0.5 * I * (up + dn);
  g[2] = -pair_theta(T, nmax, n + 1, m);
}
/* c_m Nbar_nm / (n-m)!. */
double pair_real_scale(int n, int m);

/* ---- pair_field.c ---- */
/* Lamb's pressure-mode coefficients of degree n (pair_field.c header): u = alpha_n r^2 grad p +
 * beta_n r p, alpha_n = -(n-2)/(2n(2n-1)), beta_n = (n+1)/(n(2n-1)). */
static inline void pair_lamb_alpha_beta(int n, double *al, double *be) {
  const double nn = n, d = nn * (2.0 * nn - 1.0);
  *al = -(nn - 2.0) / (2.0 * d);
  *be = (nn + 1.0) / d;
}
/* (-i c) z for real c, written out: the product C forms for the constant -c I, whose real
 * part 0 adds only signed zeros (0 * a), without the NaN test and library call of a general
 * complex product. */
static inline double complex pair_mul_minus_i(double c, double complex z) {
  double complex r;
  double *p = (double *)&r; /* (re, im): a complex has the representation of double[2] (C17 6.2.5) */
  p[0] = c * cimag(z);
  p[1] = -c * creal(z);
  return r;
}
/* pair_mode_image (below, the formulas in pair_field.c's header) with r2 = |dbar|^2 and
 * alpha_n, beta_n (pair_lamb_alpha_beta) given, for 0 <= m <= n and n + 2 <= nmax of the
 * table T: its entries are read directly (Theta_{n'}^{-1} = -conj Theta_{n'}^1), grad Theta_n^m
 * (the direct pressure field's and the image terms') once.  Inline: the cross-image blocks
 * (pair_solve.c) call it at every node for every mode. */
static inline void pair_mode_image_at(const double complex *T, const double d[3], double r2, double height, int n,
                                      int m, double al, double be, double complex u[3][3]) {
  const double complex *T1 = T + (n + 1) * (n + 2) / 2, *T2 = T + (n + 2) * (n + 3) / 2;
  const double complex t = T[n * (n + 1) / 2 + m], t1 = T1[m];
  const double complex dn = m > 0 ? T1[m - 1] : -conj(T1[1]), dn1 = m > 0 ? T2[m - 1] : -conj(T2[1]);
  /* grad Theta_n^m and grad Theta_{n+1}^m by the ladders of pair_grad_theta */
  const double complex g[3] = {0.5 * (T1[m + 1] - dn), pair_mul_minus_i(0.5, T1[m + 1] + dn), -t1};
  const double complex g1[3] = {0.5 * (T2[m + 1] - dn1), pair_mul_minus_i(0.5, T2[m + 1] + dn1), -T2[m]};
  /* the direct rotlet field grad chi x dbar at the mirror point */
  const double complex rot[3] = {g[1] * d[2] - g[2] * d[1], g[2] * d[0] - g[0] * d[2], g[0] * d[1] - g[1] * d[0]};
  const double h2 = 2.0 * height, hh = height * height;
  for (int k = 0; k < 3; k++) {
    const double s = k == 2 ? -1.0 : 1.0;
    const double complex ub0 = al * r2 * g[k] + be * d[k] * t; /* the direct pressure field */
    double complex gz = al * (-2.0 * d[k] * t1 - r2 * g1[k]) + be * d[2] * g[k];
    if (k == 2) gz += be * t;
    u[0][k] = -ub0 + s * (h2 * gz + hh * g[k]);
    u[1][k] = -g[k] + s * h2 * (-g1[k]);
    u[2][k] = -rot[k] + s * h2 * pair_mul_minus_i((double)m, g[k]);
  }
}
/* Complex velocity of the three Lamb modes built on Theta_n^m at point d
 * relative to the source centre (eta = 1): u[0] pressure mode p = Theta,
 * u[1] potential mode Phi = Theta, u[2] rotlet mode chi = Theta (docs/derivations/pair.md §3). */
void pair_mode_velocity(const double complex *T, int nmax, const double d[3], int n, int m,
                        double complex u[3][3]);
/* Lorentz reflection of the three modes at field point x (x[2] > 0): T, dbar are
 * the table and the point xbar - R_source, xbar = (x, y, -z) (docs/derivations/pair.md §5).
 * 0 <= m <= n, n + 2 <= nmax (pair_mode_image_at). */
void pair_mode_image(const double complex *T, int nmax, const double dbar[3], double height, int n,
                     int m, double complex u[3][3]);
/* Coefficients (pressure, potential) of the X and Y unknowns and the rotlet
 * coefficient of Z (docs/derivations/pair.md §3, a = eta = 1). */
void pair_lamb_weights(int n, double *pX, double *fX, double *pY, double *fY, double *cZ);

/* The real columns X, Y, Z (unknowns of type t) of one harmonic (n, m) at one point, from the
 * complex fields U of its pressure, potential and rotlet modes (pair_mode_velocity or
 * pair_mode_image): v[t] = s (w_{2t} U_0 + w_{2t+1} U_1) for t = X, Y, v[Z] = s w_4 U_2, with w
 * the Lamb weights of degree n (pair_lamb_weights) and s = pair_real_scale(n, m); the cos
 * column is Re v, the sin column Im v (docs/derivations/pair.md §2-3). */
static inline void pair_mode_columns(const double complex U[3][3], double s, const double w[5],
                                     double complex v[3][3]) {
  for (int k = 0; k < 3; k++) {
    v[PAIR_X][k] = s * (w[0] * U[0][k] + w[1] * U[1][k]);
    v[PAIR_Y][k] = s * (w[2] * U[0][k] + w[3] * U[1][k]);
    v[PAIR_Z][k] = s * w[4] * U[2][k];
  }
}

/* ---- pair_transform.c ---- */
int pair_grid_init(ewdls_pair_workspace *ws, int nth);
void pair_grid_free(ewdls_pair_workspace *ws);
/* Project ncol real vector fields given in spherical components at the nodes
 * (ws->fin, layout [(col*3 + comp)*nth + i]*nph + k, comp = r, theta, phi) onto
 * (X, Y, Z) of the real harmonics n = 1..L, m <= mmax.  out[col] points to an
 * array coef[((t*2 + cs)*(L+1) + n)*(L+1) + m] (t = X, Y, Z; cs = 0 cos, 1 sin).
 * sec NULL: all entries; else only the entries of mirror sector sec[col] (the others
 * are set to zero). */
void pair_project(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec);
/* pair_project for fields of known mirror parity (y -> -y, pair_solve.c mirror_node) given at
 * the half nodes phi_k, k <= nph/2, of each ring only, in ws->fin at
 * [((col*3 + comp)*(nph/2 + 1) + k)*nth + i]: column col of mirror sector sec[col] has r and
 * theta components even and phi odd in phi (sector 0), or the reverse (sector 1).  Only the
 * entries of sector sec[col] are computed (the others set to zero); sec non-NULL. */
void pair_project_half(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec);
/* Index of (t, cs, n, m) in a coef array of pair_project. */
static inline int pair_cidx(int L, int t, int cs, int n, int m) {
  return ((t * 2 + cs) * (L + 1) + n) * (L + 1) + m;
}
/* Store a Cartesian real vector v at node q of column col (spherical components). */
static inline void pair_put_node(ewdls_pair_workspace *ws, int col, int q, const double v[3]) {
  const int nth = ws->nth, nph = ws->nph, i = q / nph, k = q % nph;
  const double *er = ws->er + 3 * q, *et = ws->et + 3 * q, *ep = ws->ep + 3 * q;
  double *f = ws->fin + ((size_t)(col * 3) * nth + i) * nph + k;
  const size_t stride = (size_t)nth * nph;
  f[0] = v[0] * er[0] + v[1] * er[1] + v[2] * er[2];
  f[stride] = v[0] * et[0] + v[1] * et[1] + v[2] * et[2];
  f[2 * stride] = v[0] * ep[0] + v[1] * ep[1] + v[2] * ep[2];
}

/* Mirror sector of a (t, cs) pair. */
static inline int pair_sector(int t, int cs) { return t == PAIR_Z ? 1 - cs : cs; }

/* ---- pair_axial.c ---- */
/* Doubles of the rotation matrices W^n, n = 0..L, both mirror types. */
size_t pair_rotation_size(int L);
/* W^n of the rotation about y taking the axial z to the unit vector (sb, 0, cb) into ws->rot. */
void pair_rotation_build(ewdls_pair_workspace *ws, double cb, double sb);
/* W^n[cs][m_ax][m_lab] (cs = 0 cos, 1 sin harmonics; 0 <= m <= n, m >= cs). */
double pair_rotation_entry(const ewdls_pair_workspace *ws, int n, int cs, int m_ax, int m_lab);
/* z <= 0: the direct block in the axial frame (source at 0, target centre at (0, 0, sigma),
 * |sigma| >= 2); z > 0: the wall image of the sphere at height z on itself (sigma unused).
 * K[sec] (ns x ns, row-major, rows the target's projections, columns the source's unknowns,
 * zero between different m) for the unknowns of ix. */
void pair_axial_block(ewdls_pair_workspace *ws, const pair_index *ix, double sigma, double z, double *const K[2]);
/* Add K (rotate = 1: W^T K W with ws->rot, the full index; 0: K itself) to the sector
 * matrices Am as the block of source sphere src, target sphere tgt. */
void pair_axial_add(ewdls_pair_workspace *ws, const pair_index *ix, double *const K[2], int rotate,
                    gsl_matrix *const *Am, int src, int tgt);

/* ---- pair_solve.c ---- */
/* Workspace with an explicit number of Gauss-Legendre nodes nth (>= L + 1) and
 * without the exact two-sphere functions (lubrication corrections unavailable). */
ewdls_pair_workspace *pair_workspace_alloc_grid(int order_L, int nth);
/* General form: nth <= 0 selects the default grid; tw a borrowed two-sphere
 * workspace (kept by the caller, outlives ws); tw NULL and with_exact = 1
 * allocates one (about 1 s), with_exact = 0 leaves the corrections unavailable. */
ewdls_pair_workspace *pair_workspace_alloc_ext(int order_L, int nth, const ewdls_twosphere_workspace *tw,
                                               int with_exact);
/* Multipole friction (no lubrication correction) of the chosen geometry, in the
 * global frame: sphere 1 at (0,0,z1), sphere 2 at (rho,0,z2).  zeta[12][12] is
 * ordered (U1, Omega1, U2, Omega2) / (F1, T1, F2, T2), F = -zeta V in units
 * 6 pi eta a^k.  ONE_WALL fills the top-left 6x6 block only (rest zero). */
int pair_friction_raw(ewdls_pair_workspace *ws, pair_geom geom, double z1, double z2, double rho,
                      double zeta[12][12]);

/* The two-sphere-plus-wall friction and the two spheres without the wall whose multipole
 * part the sphere-sphere lubrication correction subtracts: PAIR_GEOM_TWO_WALL and
 * PAIR_GEOM_TWO_FREE of pair_friction_raw, bitwise.  Both take the direct blocks from the
 * same axial evaluation (pair_axial.c), so their truncation and quadrature errors in the
 * sphere-sphere coupling cancel in the correction (docs/derivations/pair.md §7, §9). */
int pair_friction_wall_and_free(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                                double zeta_wall[12][12], double zeta_free[12][12]);
/* The neighbour's part of the multipole friction (docs/derivations/pair.md §10):
 *   zeta^(L) = E_1 zeta1^(L)(z1) E_1^T + E_2 zeta1^(L)(z2) E_2^T + dzeta^(L),
 * zeta1^(L) one sphere alone (above the wall when wall = 1, in unbounded fluid when 0) and
 * dzeta^(L) what the other sphere adds, solved for directly (right-hand sides -C X0, C the
 * coupling blocks, X0 each sphere's own solution), so that it carries rounding relative
 * to itself, not to the O(1) friction, and vanishes exactly with the couplings.
 * dzeta in the laboratory frame (sphere 1 at (0, 0, z1), sphere 2 at (rho, 0, z2)); one
 * (may be NULL; wall = 1 only) receives the two zeta1^(L) blocks.  Llow > 0 (wall = 1 only):
 * the same at the embedded order (dzeta_low, one_low), from the same assembly.  The wall-free
 * pair is solved on its line of centres, where zeta1^(L) is Stokes' drag exactly.
 * EWDLS_EINVAL for an Llow outside [1, L), or for Llow or one with wall = 0. */
int pair_friction_split(ewdls_pair_workspace *ws, int wall, double z1, double z2, double rho, int Llow,
                        double dzeta[12][12], double one[12][12], double dzeta_low[12][12], double one_low[12][12]);
/* The free pair (no wall) on its line of centres, rotated to the laboratory frame, with
 * every unknown of order L: what the sphere-sphere lubrication correction subtracts, built
 * from the same axial blocks as the wall problem; zeta_low non-NULL: also at the embedded
 * order Llow (1 <= Llow < L). */
int pair_friction_free(ewdls_pair_workspace *ws, double z1, double z2, double rho, int Llow, double zeta[12][12],
                       double zeta_low[12][12]);
/* Height cache (see pair_hcache): init with entries of `size` doubles under max_bytes;
 * find: the entry of height z or NULL (counts a hit); slot: a place for height z (the
 * least recently used entry when full; counts a miss), NULL when out of memory. */
void pair_hcache_init(pair_hcache *c, size_t size, size_t max_bytes);
void pair_hcache_free(pair_hcache *c);
double *pair_hcache_find(pair_hcache *c, double z);
double *pair_hcache_slot(pair_hcache *c, double z);

/* ---- pair_mobility.c ---- */
/* Centre distance beyond which the sphere-sphere lubrication correction at order L is
 * below 1e-18 (docs/hydrodynamics.md "Far pairs"): it is not added there. */
double pair_lub_skip_distance(int L);

#endif
