/* ewdls_pair.h: mobility of two equal torque-free spheres above a planar no-slip wall.
 *
 * Geometry: wall z = 0, sphere radius a, sphere 1 at (0, 0, z1), sphere 2 at
 * (rho, 0, z2), lengths in units of a; admissible when z1, z2 >= 1 and
 * |r12| = sqrt(rho^2 + (z2 - z1)^2) >= 2 (ewdls_config_check_pair).
 * Mobilities in units mu0 = 1/(6 pi eta a); friction in units 6 pi eta a^k.
 *
 * Method (docs/derivations/pair.md): Lamb's solution about each sphere up to
 * multipole order L (irregular solid harmonics in a real basis), the wall through
 * the Lorentz reflection of every sphere's field, boundary conditions imposed by
 * projecting the incident field on each sphere's surface onto vector spherical
 * harmonics (Gauss-Legendre in theta, FFTW in phi), the y -> -y mirror symmetry
 * splitting the system in two (Cichocki, Felderhof, Hinsen, Wajnryb &
 * Blawzdziewicz, J. Chem. Phys. 100, 3780 (1994) for the multipole scheme;
 * Bhattacharya, Blawzdziewicz & Wajnryb, Physica A 356, 294 (2005) for the wall).
 * Lubrication: pairwise corrections in the friction representation,
 *   zeta = zeta^(L) + [zeta2^exact - zeta2^(L)] + sum_i [zeta_sw^exact(z_i) - zeta_sw^(L)(z_i)],
 * exact functions from ewdls_twosphere.h (Jeffrey & Onishi 1984) and ewdls_wall.h, evaluated
 * as zeta = sum_i zeta_sw^exact(z_i) + dzeta, dzeta the neighbour's part solved for directly
 * (docs/derivations/pair.md §10); the sphere-sphere bracket is left out where it is below
 * 1e-18 (centre distance 12.8 at L = 8; docs/hydrodynamics.md "Far pairs").
 *
 * Contact: gaps (z_i - 1 or |r12| - 2) below 1e-12 are evaluated at 1e-12 (the exact
 * lubrication functions diverge at zero gap); the returned mobilities there are finite
 * and positive definite, while the true contact limits of the logarithmically
 * vanishing components are 0 (docs/derivations/pair.md, sec. 7).
 * Large heights (z ~ 1e7) are safe and give the unbounded two-sphere limit.
 *
 * Cost (docs/hydrodynamics.md "Convergence and cost", OpenBLAS, one BLAS thread):
 * allocation ~1 s (exact two-sphere tables; milliseconds with _alloc_shared); one
 * configuration ~0.5, 1.7, 4.2, 10.5 ms of CPU at L = 4, 6, 8, 10 when its heights are in the
 * workspace's height cache (below; the quietest minutes of the measurements, solver v5).
 *
 * Thread safety: ewdls_pair_workspace_alloc/_alloc_shared/free create and destroy FFTW
 * plans and must not run concurrently with any other FFTW planning (FFTW's planner is
 * not thread-safe).  ewdls_pair_mobility only executes plans; one workspace per
 * thread.  No static mutable state.
 *
 * Reuse inside a workspace (docs/hydrodynamics.md "Convergence and cost"): the wall image of a sphere
 * on itself, that sphere's own solution and its exact friction depend on its height only and
 * are kept for the 64 most recently used heights; the free two-sphere problem of the
 * sphere-sphere correction is built from the same axial blocks as the wall problem.  Cached blocks are bitwise what a fresh evaluation gives, so a result never
 * depends on what the workspace solved before.
 */
#ifndef EWDLS_PAIR_H
#define EWDLS_PAIR_H

#include "ewdls_status.h"
#include "ewdls_twosphere.h"

/* Accepted multipole orders. */
#define EWDLS_PAIR_ORDER_MIN 1
#define EWDLS_PAIR_ORDER_MAX 40
/* Default order of the CLI (docs/hydrodynamics.md, with lubrication): max error of the
 * mobility components ~5e-12 at mid-range (1.5, 2.5, 3), ~2e-4 at (1.01, 1.01, 2.01);
 * L = 6 already gives 7e-7 at mid-range in ~2 ms, L = 8 2e-8 in ~4-5 ms (CPU time of one call,
 * build/bench/bench_pair, docs/hydrodynamics.md "Convergence and cost"). */
#define EWDLS_PAIR_ORDER_DEFAULT 12

/* Identity of the solver's hydrodynamics for the generator's mobility-sample cache
 * (src/cache/ewdls_cache.h): change it with any change that alters a result (images,
 * projections, lubrication corrections), so that stale samples are never reused.
 * The generator runs with the wall on; each cache key records the lubrication
 * corrections and the embedded lower order (v3: the lower order of a sample is the
 * embedded one of ewdls_pair_mobility_embedded, no longer a separate solve; v4: the
 * sphere-sphere blocks come from the frame of the line of centres, rotated, and the wall
 * images from half the nodes and the mirror symmetry, docs/derivations/pair.md §9; results
 * move at the level of the projection's aliasing, far below the truncation error; v5: the
 * neighbour's part of the friction solved for directly and the one-sphere part exact,
 * docs/derivations/pair.md §10, results move at the level of rounding, and the sphere-sphere
 * correction left out beyond pair_lub_skip_distance, where it is below 1e-18; the cross images
 * projected from the half ring, docs/derivations/pair.md §9, also at rounding level). */
#define EWDLS_PAIR_SOLVER_ID "ewdls-pair multipole+images+lubrication v5"

typedef struct ewdls_pair_workspace ewdls_pair_workspace;

/* Lubrication corrections (pair_mobility.c): ALL is the physics; the others exist to
 * compare with uncorrected multipole codes (docs/accuracy.md, "G2 and Table 1"). */
enum {
  EWDLS_PAIR_LUB_NONE = 0, /* raw multipole friction at order L */
  EWDLS_PAIR_LUB_ALL = 1,  /* sphere-sphere and sphere-wall corrections (default) */
  EWDLS_PAIR_LUB_WALL = 2  /* sphere-wall corrections only */
};

typedef struct {
  int lubrication; /* which lubrication corrections to add (EWDLS_PAIR_LUB_*) */
  int wall;        /* 1 (default): wall at z = 0; 0: two spheres in unbounded fluid */
} ewdls_pair_options;

typedef struct {
  /* Translational mobility of torque-free spheres, units mu0: V1 = mu11 F1 + mu12 F2,
   * V2 = mu21 F1 + mu22 F2, mu21 = mu12^T.  Indices 0, 1, 2 = x, y, z. */
  double mu11[3][3], mu12[3][3], mu22[3][3];
  /* Friction matrix (after correction, symmetrised), F = -zeta V with generalized
   * velocity (U1, Omega1, U2, Omega2) and force (F1, T1, F2, T2); units 6 pi eta a^k. */
  double zeta[12][12];
  /* Largest |zeta_ij - zeta_ji| before symmetrisation (a round-off/aliasing indicator). */
  double asym;
  /* The neighbour's part of the self-mobilities, units mu0: dmu11 = mu11 - mu_s(z1), dmu22 =
   * mu22 - mu_s(z2), with mu_s the torque-free mobility of one sphere alone (with the wall
   * and a lubrication mode: the exact one of ewdls_wall.h; EWDLS_PAIR_LUB_NONE: the same
   * multipole solver's; no wall: 1).  Computed directly (docs/derivations/pair.md §10), so
   * its rounding is relative to itself, not to mu11: far from the neighbour mu11 - mu_s
   * formed by subtraction keeps only ~1e-16 absolute. */
  double dmu11[3][3], dmu22[3][3];
} ewdls_pair_result;

/* Planning: Gauss-Legendre/FFT grid (L + 4 nodes in theta, 2L + 8 in phi), FFTW plans
 * (FFTW_ESTIMATE), matrices and the exact two-sphere tables for order L
 * (EWDLS_PAIR_ORDER_MIN..MAX) in *ws.  On failure *ws = NULL and EWDLS_EINVAL (order),
 * EWDLS_ENOMEM or EWDLS_EFAILED, message set. */
int ewdls_pair_workspace_alloc(int order_L, ewdls_pair_workspace **ws);
/* The same, borrowing the exact two-sphere tables tw (ewdls_twosphere_alloc with
 * nterms = 0, the tables of ewdls_pair_workspace_alloc): they take about 1 s to build
 * and are read-only, so one set serves any number of workspaces, orders and threads.
 * tw must outlive ws. */
int ewdls_pair_workspace_alloc_shared(int order_L, const ewdls_twosphere_workspace *tw,
                                      ewdls_pair_workspace **ws);
void ewdls_pair_workspace_free(ewdls_pair_workspace *ws);
int ewdls_pair_workspace_order(const ewdls_pair_workspace *ws);

/* lubrication = EWDLS_PAIR_LUB_ALL, wall = 1. */
void ewdls_pair_options_default(ewdls_pair_options *opts);

/* Execution: the mobility at one configuration (opts NULL: defaults).
 * EWDLS_EDOM for an inadmissible configuration; EWDLS_EFAILED if the friction
 * matrix is not positive definite (reported, never silently returned). */
int ewdls_pair_mobility(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                        const ewdls_pair_options *opts, ewdls_pair_result *result);

/* Execution with an embedded truncation-error estimate: *res is what ewdls_pair_mobility
 * gives (bitwise), *res_low the mobility at order_low (1 <= order_low < L) from the same
 * assembled multipole system: the unknowns and projections of degree <= order_low of the
 * order-L system, with the same surface grid and the same lubrication corrections taken at
 * order_low (docs/hydrodynamics.md "Embedded lower order").  It differs from a separate
 * order_low solve only by the projection's aliasing on the coarser grid, and costs one
 * LU of the smaller systems instead of a second assembly (at L = 4, order_low = 3: about
 * 10 % of a solve instead of 45 %).  The wall is required (opts->wall = 1); EWDLS_EINVAL
 * for a bad order_low or wall = 0, otherwise as ewdls_pair_mobility.  A workspace keeps one
 * order_low at a time (its per-height corrections at order_low are dropped on a change). */
int ewdls_pair_mobility_embedded(ewdls_pair_workspace *ws, double z1, double z2, double rho,
                                 const ewdls_pair_options *opts, int order_low, ewdls_pair_result *res,
                                 ewdls_pair_result *res_low);

/* Multipole friction of one sphere at height z above the wall without any
 * correction (6x6, ordered U, Omega / F, T; units 6 pi eta a^k).  For tests and
 * the lubrication correction. */
int ewdls_pair_friction_one_wall(ewdls_pair_workspace *ws, double z, double zeta[6][6]);

#endif
