/* pair_mobility.c: lubrication-corrected friction and the torque-free mobility.
 *
 * Correction in the friction representation (Cichocki et al., J. Chem. Phys. 100,
 * 3780 (1994), sec. IV; Bhattacharya, Blawzdziewicz & Wajnryb, Physica A 356, 294
 * (2005)), units 6 pi eta a^k:
 *   zeta = zeta^(L) + [zeta2^exact(r12) - zeta2^(L)(r12)]
 *        + sum_i E_i [zeta_sw^exact(z_i) - zeta_sw^(L)(z_i)] E_i^T,
 * zeta2 the two spheres without the wall (Jeffrey & Onishi 1984 via
 * ewdls_twosphere.h; the multipole part from the same solver at the same L on the
 * line of centres), zeta_sw one sphere above the wall (ewdls_wall.h; multipole part
 * at the same L), E_i the embedding of sphere i's 6x6 block.  The differences in
 * brackets carry the slowly converging near-contact part of each pair interaction.
 * Evaluated as zeta = zeta0 + dzeta (docs/derivations/pair.md §10): zeta0 the exact
 * one-sphere frictions, dzeta the neighbour's part of zeta^(L) solved for directly
 * (pair_friction_split; the multipole one-sphere frictions cancel identically) plus the
 * sphere-sphere bracket where it is above 1e-18.
 * Then mu = zeta^{-1} (Cholesky: positive definiteness checked), torque-free
 * translational blocks mu11, mu12, mu22 in units mu0 = 1/(6 pi eta a), and the
 * neighbour's part of the self-mobilities mu - zeta0^{-1} = -zeta0^{-1} dzeta mu.
 *
 * Contact: the exact functions diverge at zero gap (1/gap and ln(1/gap)); gaps below
 * PAIR_GAP_FLOOR are evaluated at the floor (docs/derivations/pair.md: the mobility
 * there differs from its contact limit by O(1/ln(1/floor)) in the tangential
 * relative motion, about 3.6%, and by O(floor) in the normal relative motion).
 */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "ewdls_config.h"
#include "ewdls_twosphere.h"
#include "ewdls_wall.h"
#include "pair_internal.h"
#include "gsl_internal.h"

#define PAIR_GAP_FLOOR 1e-12

/* 6x6 sphere-wall friction from ewdls_wall (convention of that header:
 * F_x = -(tt U_x + tr Omega_y), T_y = -(rt U_x + rr Omega_y); rotated by 90 degrees
 * about z for the y components: U_y couples to -Omega_x). */
static int wall_exact(double z, double eps_hint, double out[6][6]) {
  ewdls_wall_friction f;
  double eps = eps_hint >= 0 ? eps_hint : z - 1.0;
  if (eps < PAIR_GAP_FLOOR) eps = PAIR_GAP_FLOOR;
  int s = ewdls_wall_friction_compute_gap(eps, &f);
  if (s) return s;
  memset(out, 0, 36 * sizeof(double));
  out[0][0] = out[1][1] = f.tt_par;
  out[2][2] = f.tt_perp;
  out[3][3] = out[4][4] = f.rr_par;
  out[5][5] = f.rr_perp;
  out[0][4] = f.tr_par;
  out[4][0] = f.rt_par;
  out[1][3] = -f.tr_par;
  out[3][1] = -f.rt_par;
  return EWDLS_SUCCESS;
}

/* 12x12 two-sphere friction in the order (U1, Omega1, U2, Omega2). */
static int twosphere_exact(const ewdls_twosphere_workspace *tw, const double r[3], double out[12][12]) {
  double R[144];
  double rr[3] = {r[0], r[1], r[2]};
  double s = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (s - 2.0 < PAIR_GAP_FLOOR) {
    const double f = (2.0 + PAIR_GAP_FLOOR) / s;
    for (int k = 0; k < 3; k++) rr[k] *= f;
  }
  int st = ewdls_twosphere_matrices(tw, rr, R, NULL);
  if (st) return st;
  /* theirs: (U1, U2, Omega1, Omega2); mine: (U1, Omega1, U2, Omega2) */
  static const int blk[4] = {0, 2, 1, 3};
  for (int bi = 0; bi < 4; bi++)
    for (int bj = 0; bj < 4; bj++)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          out[3 * bi + a][3 * bj + b] = R[(3 * blk[bi] + a) * 12 + 3 * blk[bj] + b];
  return EWDLS_SUCCESS;
}

/* Far pairs (docs/hydrodynamics.md "Far pairs", tests/bench/bench_lub_far.c): the correction
 * zeta2^exact - zeta2^(L) is the free pair's truncation error, measured below
 *   B(L, s) = 0.5 * 12^-L * (4/s)^(2L + 2)
 * at every s = 4 .. 32 and L = 2 .. 12 where it stands above rounding (at most 0.55 B; it
 * falls like s^-(2L+2.4 .. 3.4), faster than B).  Where B < 1e-18, a hundredth of the rounding of an O(1)
 * entry (2^-53), adding it would only add that rounding (5e-16 measured, the difference of
 * two O(1) frictions) to the neighbour's part; it is left out there. */
#define LUB_SKIP_BOUND 1e-18

double pair_lub_skip_distance(int L) {
  return 4.0 * pow(0.5 * pow(12.0, -L) / LUB_SKIP_BOUND, 1.0 / (2.0 * L + 2.0));
}

/* The parts of the corrected friction zeta = zeta0 + dzeta (docs/derivations/pair.md §10):
 * zeta0 the two spheres alone (block diagonal, symmetric) with its inverse mu0, dzeta what
 * the neighbour adds, including the lubrication correction. */
typedef struct {
  double zeta0[12][12], mu0[12][12], dzeta[12][12];
} pair_parts;

/* zm[0..35] = the 6x6 src (row-major, stride ld) symmetrised, zm[36..71] its inverse (Cholesky). */
static int one_sphere(const double *src, size_t ld, double zm[72]) {
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) zm[6 * i + j] = zm[36 + 6 * i + j] = 0.5 * (src[i * ld + j] + src[j * ld + i]);
  gsl_matrix_view M = gsl_matrix_view_array(zm + 36, 6, 6);
  if (EWDLS_GSL(gsl_linalg_cholesky_decomp1(&M.matrix)) || EWDLS_GSL(gsl_linalg_cholesky_invert(&M.matrix)))
    return ewdls_status_set(EWDLS_EFAILED, "pair mobility: one-sphere friction not positive definite");
  return EWDLS_SUCCESS;
}

/* Block b of zeta0 and mu0 of p from zm (one_sphere's layout). */
static void put_block(pair_parts *p, int b, const double zm[72]) {
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      p->zeta0[6 * b + i][6 * b + j] = zm[6 * i + j];
      p->mu0[6 * b + i][6 * b + j] = zm[36 + 6 * i + j];
    }
}

/* Block b of p and pl (may be NULL) from the one-sphere friction src (stride ld). */
static int put_one(pair_parts *p, int b, const double *src, size_t ld) {
  double zm[72];
  int s = one_sphere(src, ld, zm);
  if (!s) put_block(p, b, zm);
  return s;
}

/* zeta0 of the sphere at height z: the exact one-sphere friction (ewdls_wall.h), kept by height
 * with its inverse (ws->wall_exact; a cached entry is bitwise a fresh one). */
static int put_exact(ewdls_pair_workspace *ws, double z, int b, pair_parts *p, pair_parts *pl) {
  double *c = pair_hcache_find(&ws->wall_exact, z);
  if (!c) {
    double we[6][6], zm[72];
    int s;
    if ((s = wall_exact(z, -1.0, we)) || (s = one_sphere(&we[0][0], 6, zm))) return s;
    if (!(c = pair_hcache_slot(&ws->wall_exact, z)))
      return ewdls_status_set(EWDLS_ENOMEM, "pair: out of memory (height cache)");
    memcpy(c, zm, sizeof zm);
  }
  put_block(p, b, c);
  if (pl) put_block(pl, b, c);
  return EWDLS_SUCCESS;
}

/* The parts at order L (p) and, Llow > 0, at the embedded order (pl), for options o. */
static int parts_compute(ewdls_pair_workspace *ws, double z1, double z2, double rho, const ewdls_pair_options *o,
                         int Llow, pair_parts *p, pair_parts *pl) {
  const int lub = o->lubrication;
  if (lub != EWDLS_PAIR_LUB_NONE && lub != EWDLS_PAIR_LUB_ALL && lub != EWDLS_PAIR_LUB_WALL)
    return ewdls_status_set(EWDLS_EINVAL, "pair: unknown lubrication mode %d", lub);
  if (lub == EWDLS_PAIR_LUB_ALL && !ws->tw)
    return ewdls_status_set(EWDLS_EINVAL, "pair: this workspace has no exact two-sphere functions");
  const int raw_one = o->wall && lub == EWDLS_PAIR_LUB_NONE;
  /* where the sphere-sphere correction zeta2^exact - zeta2^(L) is above LUB_SKIP_BOUND */
  const double sdist = hypot(rho, z2 - z1);
  const int lub_ss = lub == EWDLS_PAIR_LUB_ALL;
  const int at_L = lub_ss && sdist < pair_lub_skip_distance(ws->L);
  const int at_low = lub_ss && pl && sdist < pair_lub_skip_distance(Llow);
  double one[12][12], one_low[12][12];
  int s = EWDLS_SUCCESS;
  /* the free pair with the correction is zeta2^exact itself (below): no multipole solve */
  if (o->wall || !at_L)
    s = pair_friction_split(ws, o->wall, z1, z2, rho, Llow, p->dzeta, raw_one ? one : NULL, pl ? pl->dzeta : NULL,
                            raw_one && pl ? one_low : NULL);
  if (s) return s;
  pair_parts *q[2] = {p, pl};
  for (int k = 0; k < 2; k++)
    if (q[k]) {
      memset(q[k]->zeta0, 0, sizeof q[k]->zeta0);
      memset(q[k]->mu0, 0, sizeof q[k]->mu0);
    }
  if (!o->wall) {
    /* one sphere in unbounded fluid: Stokes' drag, 1 and 4/3 in units 6 pi eta a^k */
    for (int i = 0; i < 12; i++) {
      p->zeta0[i][i] = i % 6 < 3 ? 1.0 : 4.0 / 3.0;
      p->mu0[i][i] = i % 6 < 3 ? 1.0 : 0.75;
    }
  } else if (raw_one) {
    for (int b = 0; b < 2; b++)
      if ((s = put_one(p, b, &one[6 * b][6 * b], 12)) || (pl && (s = put_one(pl, b, &one_low[6 * b][6 * b], 12))))
        return s;
  } else {
    if ((s = put_exact(ws, z1, 0, p, pl)) || (s = put_exact(ws, z2, 1, p, pl))) return s;
  }
  if (!at_L && !at_low) return EWDLS_SUCCESS;
  double ex[12][12], ml[12][12], mll[12][12];
  const double r[3] = {rho, 0.0, z2 - z1};
  if ((s = twosphere_exact(ws->tw, r, ex))) return s;
  if (!o->wall) {
    /* the free pair itself: zeta = zeta2^exact */
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) p->dzeta[i][j] = ex[i][j] - p->zeta0[i][j];
    return EWDLS_SUCCESS;
  }
  /* like for like: the free pair from the same axial blocks as the wall problem (at s = 2.1,
   * L = 8 the raw friction moved by 7e-3 between laboratory-frame grids; the error cancels
   * only in this subtraction, docs/derivations/pair.md §9) */
  if ((s = pair_friction_free(ws, z1, z2, rho, Llow, ml, at_low ? mll : NULL))) return s;
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      if (at_L) p->dzeta[i][j] += ex[i][j] - ml[i][j];
      if (at_low) pl->dzeta[i][j] += ex[i][j] - mll[i][j];
    }
  return EWDLS_SUCCESS;
}

/* Symmetrise the neighbour's part (recording its asymmetry), invert zeta = zeta0 + dzeta
 * (Cholesky), keep the torque-free translational blocks, and the neighbour's part of the
 * self-mobilities directly: mu - mu0 = -mu0 dzeta mu (exact for mu0 = zeta0^-1, mu = zeta^-1),
 * a product of the small dzeta with O(1) matrices, so no O(1) numbers are subtracted. */
static int mobility_from_parts(double z1, double z2, double rho, int L, pair_parts *p, ewdls_pair_result *res) {
  double asym = 0.0, zeta[12][12];
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < i; j++) {
      const double d = fabs(p->dzeta[i][j] - p->dzeta[j][i]);
      if (d > asym) asym = d;
      p->dzeta[i][j] = p->dzeta[j][i] = 0.5 * (p->dzeta[i][j] + p->dzeta[j][i]);
    }
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) zeta[i][j] = p->zeta0[i][j] + p->dzeta[i][j];
  res->asym = asym;
  memcpy(res->zeta, zeta, sizeof res->zeta);
  gsl_matrix_view M = gsl_matrix_view_array(&zeta[0][0], 12, 12);
  if (EWDLS_GSL(gsl_linalg_cholesky_decomp1(&M.matrix))) /* GSL_EDOM: not positive definite */
    return ewdls_status_set(EWDLS_EFAILED,
                            "pair mobility: friction matrix not positive definite at z1 = %g, z2 = %g, "
                            "rho = %g (L = %d)",
                            z1, z2, rho, L);
  if (EWDLS_GSL(gsl_linalg_cholesky_invert(&M.matrix)))
    return ewdls_status_set(EWDLS_EFAILED, "pair mobility: inversion failed");
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      res->mu11[a][b] = zeta[a][b];
      res->mu12[a][b] = zeta[a][6 + b];
      res->mu22[a][b] = zeta[6 + a][6 + b];
    }
  /* t = dzeta mu on the translational columns of each sphere, then -mu0 t on its rows */
  for (int sph = 0; sph < 2; sph++) {
    const int o = 6 * sph;
    double t[6][3];
    for (int i = 0; i < 6; i++)
      for (int b = 0; b < 3; b++) {
        double v = 0.0;
        for (int k = 0; k < 12; k++) v += p->dzeta[o + i][k] * zeta[k][o + b];
        t[i][b] = v;
      }
    double(*d)[3] = sph ? res->dmu22 : res->dmu11;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        double v = 0.0;
        for (int k = 0; k < 6; k++) v += p->mu0[o + a][o + k] * t[k][b];
        d[a][b] = -v;
      }
  }
  return EWDLS_SUCCESS;
}

/* Arguments common to both entry points: the options (NULL: defaults) and the
 * configuration's admissibility. */
static int mobility_args(ewdls_pair_workspace *ws, double z1, double z2, double rho, const ewdls_pair_options *opts,
                         const void *res, ewdls_pair_options *o) {
  if (!ws || !res) return ewdls_status_set(EWDLS_EINVAL, "pair mobility: NULL argument");
  if (opts)
    *o = *opts;
  else
    ewdls_pair_options_default(o);
  if (o->wall) return ewdls_config_check_pair(z1, z2, rho);
  if (!isfinite(z1) || !isfinite(z2) || !isfinite(rho) || rho < 0.0 || hypot(rho, z2 - z1) < 2.0)
    return ewdls_status_set(EWDLS_EDOM, "|r12| = %.17g < 2 or not finite: the spheres overlap", hypot(rho, z2 - z1));
  return EWDLS_SUCCESS;
}

int ewdls_pair_mobility(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                        const ewdls_pair_options *opts, ewdls_pair_result *res) {
  ewdls_pair_options o;
  int s = mobility_args(ws, z1, z2, rho, opts, res, &o);
  if (s) return s;
  pair_parts p;
  if ((s = parts_compute(ws, z1, z2, rho, &o, 0, &p, NULL))) return s;
  return mobility_from_parts(z1, z2, rho, ws->L, &p, res);
}

int ewdls_pair_mobility_embedded(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                                 const ewdls_pair_options *opts, int order_low, ewdls_pair_result *res,
                                 ewdls_pair_result *res_low) {
  ewdls_pair_options o;
  int s = mobility_args(ws, z1, z2, rho, opts, res_low ? (const void *)res : NULL, &o);
  if (s) return s;
  if (!o.wall) return ewdls_status_set(EWDLS_EINVAL, "pair mobility: the embedded order needs the wall (wall = 1)");
  if (order_low < 1 || order_low >= ws->L)
    return ewdls_status_set(EWDLS_EINVAL, "pair solve: embedded order %d outside [1, %d)", order_low, ws->L);
  pair_parts p, pl;
  if ((s = parts_compute(ws, z1, z2, rho, &o, order_low, &p, &pl)) ||
      (s = mobility_from_parts(z1, z2, rho, ws->L, &p, res)))
    return s;
  return mobility_from_parts(z1, z2, rho, order_low, &pl, res_low);
}
