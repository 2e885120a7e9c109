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
 * Then mu = zeta^{-1} (Cholesky: positive definiteness checked), torque-free
 * translational blocks mu11, mu12, mu22 in units mu0 = 1/(6 pi eta a).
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

/* Sphere-wall corrections: each sphere's 6x6 block gets exact - multipole(L) of the
 * single sphere above the wall, a function of its height alone (kept per height in
 * ws->wall_corr; bitwise the fresh value, pair_hcache).  zeta_low non-NULL: the same at
 * the embedded order ws->Llow (ws->wall_corr_low), from the same one-wall solve. */
static int pair_wall_corrections(ewdls_pair_workspace *ws, double z1, double z2, double zeta[12][12],
                                 double zeta_low[12][12]) {
  const double zs[2] = {z1, z2};
  for (int k = 0; k < 2; k++) {
    const double *c = pair_hcache_find(&ws->wall_corr, zs[k]);
    const double *cl = zeta_low ? pair_hcache_find(&ws->wall_corr_low, zs[k]) : NULL;
    if (!c || (zeta_low && !cl)) {
      double we[6][6], wl[12][12], wll[12][12];
      int s;
      if ((s = wall_exact(zs[k], -1.0, we))) return s;
      if (zeta_low) s = pair_friction_embedded(ws, PAIR_GEOM_ONE_WALL, zs[k], zs[k], 0.0, ws->Llow, wl, NULL, wll, NULL);
      else s = pair_friction_raw(ws, PAIR_GEOM_ONE_WALL, zs[k], zs[k], 0.0, wl);
      if (s) return s;
      double *d = c ? NULL : pair_hcache_slot(&ws->wall_corr, zs[k]);
      double *dl = zeta_low && !cl ? pair_hcache_slot(&ws->wall_corr_low, zs[k]) : NULL;
      if ((!c && !d) || (zeta_low && !cl && !dl))
        return ewdls_status_set(EWDLS_ENOMEM, "pair: out of memory (height cache)");
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
          if (d) d[6 * i + j] = we[i][j] - wl[i][j];
          if (dl) dl[6 * i + j] = we[i][j] - wll[i][j];
        }
      if (d) c = d;
      if (dl) cl = dl;
    }
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) {
        zeta[6 * k + i][6 * k + j] += c[6 * i + j];
        if (zeta_low) zeta_low[6 * k + i][6 * k + j] += cl[6 * i + j];
      }
  }
  return EWDLS_SUCCESS;
}

int pair_friction_corrected(ewdls_pair_workspace *ws, double z1, double z2, double rho, int wall,
                            int lubrication, double zeta[12][12]) {
  int s;
  double ml[12][12];
  if (wall && lubrication == EWDLS_PAIR_LUB_ALL) {
    /* the wall problem and the free two spheres it subtracts, from one evaluation */
    if ((s = pair_friction_wall_and_free(ws, z1, z2, rho, zeta, ml))) return s;
  } else if (wall) {
    if ((s = pair_friction_raw(ws, PAIR_GEOM_TWO_WALL, z1, z2, rho, zeta))) return s;
  } else {
    if ((s = pair_friction_raw(ws, PAIR_GEOM_TWO_FREE, z1, z2, rho, zeta))) return s;
  }
  if (lubrication == EWDLS_PAIR_LUB_NONE) return EWDLS_SUCCESS;
  if (lubrication != EWDLS_PAIR_LUB_ALL && lubrication != EWDLS_PAIR_LUB_WALL)
    return ewdls_status_set(EWDLS_EINVAL, "pair: unknown lubrication mode %d", lubrication);
  if (lubrication == EWDLS_PAIR_LUB_WALL) {
    if (!wall) return EWDLS_SUCCESS; /* no wall: nothing to correct */
    return pair_wall_corrections(ws, z1, z2, zeta, NULL);
  }
  if (!ws->tw)
    return ewdls_status_set(EWDLS_EINVAL, "pair: this workspace has no exact two-sphere functions");
  double ex[12][12];
  const double r[3] = {rho, 0.0, z2 - z1};
  if ((s = twosphere_exact(ws->tw, r, ex))) return s;
  /* With the wall, ml is the free pair built from the same sphere-sphere blocks as the
   * wall solve (pair_friction_wall_and_free: both from the axial evaluation of
   * pair_axial.c): the quadrature error of the neighbour's field (at s = 2.1, L = 8 the raw
   * friction moved by 7e-3 between laboratory-frame grids) cancels only in a like-for-like
   * subtraction (docs/derivations/pair.md §9). */
  if (!wall) memcpy(ml, zeta, sizeof ml);
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) zeta[i][j] += ex[i][j] - ml[i][j];
  return wall ? pair_wall_corrections(ws, z1, z2, zeta, NULL) : EWDLS_SUCCESS;
}

int pair_friction_corrected_embedded(ewdls_pair_workspace *ws, double z1, double z2, double rho, int lubrication,
                                     int Llow, double zeta[12][12], double zeta_low[12][12]) {
  if (lubrication != EWDLS_PAIR_LUB_NONE && lubrication != EWDLS_PAIR_LUB_ALL && lubrication != EWDLS_PAIR_LUB_WALL)
    return ewdls_status_set(EWDLS_EINVAL, "pair: unknown lubrication mode %d", lubrication);
  if (lubrication == EWDLS_PAIR_LUB_ALL && !ws->tw)
    return ewdls_status_set(EWDLS_EINVAL, "pair: this workspace has no exact two-sphere functions");
  const int all = lubrication == EWDLS_PAIR_LUB_ALL;
  double ml[12][12], mll[12][12];
  int s = pair_friction_embedded(ws, PAIR_GEOM_TWO_WALL, z1, z2, rho, Llow, zeta, all ? ml : NULL, zeta_low,
                                 all ? mll : NULL);
  if (s || lubrication == EWDLS_PAIR_LUB_NONE) return s;
  if (all) {
    /* the like-for-like subtraction of pair_friction_corrected, at both orders */
    double ex[12][12];
    const double r[3] = {rho, 0.0, z2 - z1};
    if ((s = twosphere_exact(ws->tw, r, ex))) return s;
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) {
        zeta[i][j] += ex[i][j] - ml[i][j];
        zeta_low[i][j] += ex[i][j] - mll[i][j];
      }
  }
  return pair_wall_corrections(ws, z1, z2, zeta, zeta_low);
}

/* Symmetrise the friction (recording the asymmetry), invert it (Cholesky) and keep the
 * torque-free translational blocks. */
static int mobility_from_friction(double z1, double z2, double rho, int L,
                                  double zeta[12][12], ewdls_pair_result *res) {
  double asym = 0.0;
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < i; j++) {
      const double d = fabs(zeta[i][j] - zeta[j][i]);
      if (d > asym) asym = d;
      zeta[i][j] = zeta[j][i] = 0.5 * (zeta[i][j] + zeta[j][i]);
    }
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
  double zeta[12][12];
  if ((s = pair_friction_corrected(ws, z1, z2, rho, o.wall, o.lubrication, zeta))) return s;
  return mobility_from_friction(z1, z2, rho, ws->L, zeta, res);
}

int ewdls_pair_mobility_embedded(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                                 const ewdls_pair_options *opts, int order_low, ewdls_pair_result *res,
                                 ewdls_pair_result *res_low) {
  ewdls_pair_options o;
  int s = mobility_args(ws, z1, z2, rho, opts, res_low ? (const void *)res : NULL, &o);
  if (s) return s;
  if (!o.wall) return ewdls_status_set(EWDLS_EINVAL, "pair mobility: the embedded order needs the wall (wall = 1)");
  double zeta[12][12], zeta_low[12][12];
  if ((s = pair_friction_corrected_embedded(ws, z1, z2, rho, o.lubrication, order_low, zeta, zeta_low)) ||
      (s = mobility_from_friction(z1, z2, rho, ws->L, zeta, res)))
    return s;
  return mobility_from_friction(z1, z2, rho, order_low, zeta_low, res_low);
}
