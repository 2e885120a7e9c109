/* ewdls_dist.h: the distinct (two-sphere) part H2_dist of the near-wall hydrodynamic function.
 *
 * docs/derivations/distinct-part.md §1, per unit of phi (lengths in units of the radius a, v0 = 4 pi/3):
 *   H2_dist(kappa, Q) = (kappa/v0) int dz1 int_{z2>1, |r12|>2} d^3r2
 *                        e^{-kappa(z1+z2)/2} e^{iQ.(r1-r2)} mu12(r1, r2)/mu0 .
 * Components (docs/derivations/distinct-part.md, which derives everything below):
 *   H_par  = x.H.x,  H_perp = z.H.z,  H_I = 2 Im H_zx,  H_R = 2 Re H_xz,
 * so that Gamma S_w/D0 = (k^2/4 + Qz^2) H_perp + Qx^2 H_par - (k/2) Qx H_I + Qx Qz H_R
 * (the minus sign of docs/derivations/experiment.md §7).  With u = z1 - 1, delta = z2 - z1
 * >= 0 (the z1 <-> z2 fold), k = kappa a, q = Q_par a, p = Q_perp a:
 *   H_par  = (3k/2) e^{-k} int du dd e^{-k u - k dd/2} cos(p dd) [T_rr^0 - T_rr^2 + T_pp^0 + T_pp^2]
 *   H_perp =  3k    e^{-k} int du dd e^{-k u - k dd/2} cos(p dd)  T_zz^0
 *   H_I    =  3k    e^{-k} int du dd e^{-k u - k dd/2} cos(p dd) [T_rz^1 - T_zr^1]
 *   H_R    = -3k    e^{-k} int du dd e^{-k u - k dd/2} sin(p dd) [T_rz^1 + T_zr^1]
 *   T_c^n(z1, z2) = int_{rho_min}^inf rho drho M_c(z1, z2, rho) J_n(q rho),
 *   rho_min = sqrt(max(0, 4 - dd^2)),
 * where M is mu12 in the configuration frame of ewdls_pair_mobility (sphere 1 at (0,0,z1),
 * sphere 2 at (rho,0,z2), z1 <= z2): M_rr = mu12[0][0], M_pp = mu12[1][1], M_zz = mu12[2][2],
 * M_rz = mu12[0][2], M_zr = mu12[2][0].  H_par, H_perp, H_I are even in Q_perp, H_R odd;
 * all four are real.  With mu12 -> identity, H_par = H_perp = S2_dist (ewdls_structure.h).
 *
 * Quadrature (plan): composite Clenshaw-Curtis product rules.  On every panel the smooth
 * factor (M in rho, T in u and delta) is interpolated in the panel's Chebyshev points and
 * the kernel (rho J_n(q rho), e^{-k u}, e^{-k dd/2} cos/sin(p dd)) is integrated exactly
 * against the interpolant (fine Gauss-Legendre per sub-interval), so oscillations in
 * Q_par and Q_perp cost no mobility samples.  Lateral panels: [rho_min, 4] (quadratic map,
 * contact; max(n_rho, one interval per period 2 pi/q of the largest q) intervals), then
 * [4, 8], [8, 16], ... (n_rho each) up to rho_max >= rho_factor (z2 + 2); beyond rho_max
 * the fitted tail A rho^-p0 + B rho^-p1 (fit at rho_max and 0.75 rho_max) is integrated
 * semi-analytically.  Error estimate: |full rule - embedded half rule (every other node)|
 * + |2-term tail - 1-term tail|.
 *
 * Plan / execute (FFTW style): the plan lists the configurations; the caller evaluates
 * ewdls_pair_mobility there (any order, threads, cache); execute sums in a fixed order
 * (bitwise reproducible).  A plan is read-only during execute: one plan, many threads.
 * Its weights can be computed on threads too (ewdls_dist_plan_weights_part).
 * No static mutable state.
 *
 * EWDLS-facing units: points are (kd, qpar, qperp) = (kappa d, Q_par d, Q_perp d).
 */
#ifndef EWDLS_DIST_H
#define EWDLS_DIST_H

#include <stddef.h>

#include "ewdls_status.h"

typedef struct {
  double kd, qpar, qperp; /* kappa d > 0, Q_par d > 0, Q_perp d (any sign) */
} ewdls_dist_point;

typedef struct {
  int n_z;           /* Clenshaw-Curtis intervals per panel in u and delta (even, 2..64) */
  int n_rho;         /* Clenshaw-Curtis intervals per lateral panel (even, 2..64) */
  double tail;       /* drop weight below e^{-tail}: u_max = tail/k_min, dd_max = 2 tail/k_min */
  double rho_factor; /* lateral samples up to rho_max >= rho_factor (z2 + 2) (units a) */
  int tail_pow[2];   /* tail model exponents p0 < p1 (p0 = 0 allowed: constant, Abel sense) */
} ewdls_dist_accuracy;

/* Presets: 0 draft (n_z 4, n_rho 4, rho_factor 6), 1 standard (8, 8, 10), 2 high (12, 12, 16);
 * tail 36, tail_pow {3, 5} (docs/derivations/pair.md §5: mu12_rr ~ 9 z1 z2/rho^3).  EWDLS_EINVAL otherwise. */
int ewdls_dist_accuracy_preset(int level, ewdls_dist_accuracy *acc);

typedef struct ewdls_dist_plan ewdls_dist_plan;

/* Plan for npoints points (all kd > 0, qpar > 0 finite) in *plan; on failure *plan =
 * NULL and EWDLS_EINVAL, EWDLS_EDOM, EWDLS_ENOMEM or EWDLS_EFAILED, message set. */
int ewdls_dist_plan_alloc(size_t npoints, const ewdls_dist_point *points, const ewdls_dist_accuracy *acc,
                          ewdls_dist_plan **plan);
void ewdls_dist_plan_free(ewdls_dist_plan *plan);

/* The same plan in two steps, for callers with threads: the configurations first, then
 * the quadrature weights in parts.  The weights are most of a plan's cost (about 1e8
 * Bessel-function values for the generator's whole grid: 75 s of CPU at the smoke
 * preset, docs/accuracy.md §5 "Where the time goes"); they are independent per Q_par
 * value, per kd and per (kd, Q_perp) pair, and part p of n computes those whose index is
 * p mod n.  ewdls_dist_plan_alloc_configs gives a plan whose configurations
 * (ewdls_dist_plan_configs) are complete and whose weights are not; after
 * ewdls_dist_plan_weights_part for every part 0 .. nparts-1 (any order, distinct parts on
 * concurrent threads: each writes only its own slices) the plan is bitwise that of
 * ewdls_dist_plan_alloc (= the two steps with nparts = 1).  Execute refuses a plan with
 * missing parts (EWDLS_EINVAL).  weights_part: EWDLS_EINVAL for part >= nparts,
 * EWDLS_ENOMEM, EWDLS_EFAILED if a tail integral failed (then free the plan). */
int ewdls_dist_plan_alloc_configs(size_t npoints, const ewdls_dist_point *points, const ewdls_dist_accuracy *acc,
                                  ewdls_dist_plan **plan);
int ewdls_dist_plan_weights_part(ewdls_dist_plan *plan, size_t part, size_t nparts);

/* The configurations to sample: arrays of length *n owned by the plan, units a,
 * z1[i] <= z2[i], rho[i] >= rho_min(z1, z2) (admissible for ewdls_pair_mobility). */
void ewdls_dist_plan_configs(const ewdls_dist_plan *plan, size_t *n, const double **z1,
                             const double **z2, const double **rho);

typedef struct {
  ewdls_result par, perp, hi, hr; /* H_par, H_perp, H_I = 2 Im H_zx, H_R = 2 Re H_xz (phi^-1) */
} ewdls_dist_value;

/* mu12[i] = ewdls_pair_result.mu12 at configuration i (units mu0).  out[npoints].
 * EWDLS_EINVAL on NULL or non-finite samples. */
int ewdls_dist_execute(const ewdls_dist_plan *plan, const double (*mu12)[3][3],
                       ewdls_dist_value *out);
/* The same for the points whose Q_par is the plan's iq-th distinct value with
 * iq % nparts == part (0 <= part < nparts); the other out[] are not touched.  Each point's
 * sums are those of ewdls_dist_execute, in the same order (bitwise the same out[i]), and
 * the parts are disjoint: nparts threads, each with its own part, fill out[] together
 * (the plan is read-only).  EWDLS_EINVAL also for part >= nparts. */
int ewdls_dist_execute_part(const ewdls_dist_plan *plan, const double (*mu12)[3][3], size_t part,
                            size_t nparts, ewdls_dist_value *out);

#endif
