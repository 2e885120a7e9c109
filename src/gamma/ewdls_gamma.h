/* ewdls_gamma.h: the first cumulant Gamma = Gamma1 + phi Gamma2 near the wall and all its
 * parts, from the stored tables (analyst-facing layer of ewdls-query gamma / h2 /
 * isosbestic / scene).
 *
 * Physics: docs/conventions.md §2-5; derivation of every formula below (and of the sign of the
 * H_I term): docs/derivations/gamma.md.  Units (docs/conventions.md §1): kd = kappa d, qpar =
 * Q_par d, qperp = Q_perp d, rates in D0/d^2, H in mu0 (per unit phi for the second
 * virial terms), S dimensionless with the EWDLS normalisation S1 = exp(-kappa a).
 *
 *   w_perp = kd^2/4 + qperp^2,  w_par = qpar^2,
 *   Gamma1 = w_par G1_par + w_perp G1_perp,
 *   Gamma2 = sum_{c = par, perp} w_c [G2_c + (H2dist_c - G1_c S2_dist)/S1]
 *            + [-(kd/2) qpar H_I + qpar qperp H_R]/S1,
 *   Gamma  = Gamma1 + phi Gamma2,
 *   Sw     = S1 + phi (S2_self + S2_dist),
 *   H1_c   = S1 G1_c,  H2self_c = S1 G2_c + G1_c S2_self,
 * H_I = 2 Im H_zx, H_R = 2 Re H_xz (the sign convention of
 * ewdls_experiment_gamma_components, docs/derivations/experiment.md §7).
 *
 * Where each number comes from (measured on the shipped tables/ewdls.h5, numbers in
 * docs/derivations/gamma.md §5):
 *   - S1, S2_self: closed forms (src/cluster/ewdls_structure.h).
 *   - G1: interpolated from /g1 (LOG axis) when its error estimate is below 1e-9, as on
 *     the 100-per-decade grid of schema v2 (~1e-11, the size of G1's own quadrature
 *     error); otherwise (older, coarser files: ~1e-7 at 10 per decade; kd outside the
 *     grid) computed directly (ewdls_average_g1, 46 ms per kd).  A table keeps the
 *     whole self part (G1, G2, S1, S2_self and the H built from them) of the last kd.
 *   - G2: interpolated from /g2 (LOG axis in kd, error estimate <= 4e-6 against stored
 *     errors 1e-4 .. 5e-4: well below), microseconds; the direct path (quadrature over
 *     the /self Delta(z1) table, ewdls_g2_eval) takes 0.3 s per kd.
 *   - H2dist_c, H_I, H_R, S2_dist: interpolated from /h2 (tensor-product not-a-knot
 *     splines, src/interp; LOG axis in kd, EVEN axis in qperp; H_R is odd in qperp and
 *     is mirrored with a sign change on a linear axis instead).  The tables are divided
 *     by S1 at every kd node (docs/interpolation.md §4: the raw tables carry exp(-kd/2),
 *     which is under-resolved in ln kd), which is also what enters Gamma2.  Every query
 *     has one kd, so the tables are evaluated as a kd slice: collapsed along kd with the
 *     local 6-node Lagrange stencil in ln kd (docs/derivations/kd-stencil.md: error
 *     O(h^6), exact at the nodes), then a 2-D spline plan over (qperp, qpar), built on
 *     first use at a kd and cached (21 x 51 x 199 grid: 20 ms per kd instead of 1 s for
 *     full 3-D plans, 35 MB instead of 170 MB).  Only the 8 kd slices of the stencil's
 *     error-estimate window are read from the file, on first use, through the table's
 *     own handle on it (ewdls_db_reopen), so the caller may close db after loading (the
 *     first kd's window through a scratch buffer, later ones kept: EWDLS_GAMMA_KEEP_SLICES).
 *     The five plans of a point share its location and are evaluated together, along a
 *     Q_par scan at one Q_perp from lines (ewdls_interp_line; bitwise the plans' own
 *     results); with a Q_perp hint (ewdls_gamma_table_qperp_range) the plans hold only the
 *     Q_perp nodes the hinted points read (bitwise the same results).
 *     Outside the stored grid: EWDLS_ERANGE, message naming the quantity, the axis and
 *     its range.  Length-1 axes (a database for a single kd slice) work when the query
 *     sits on the node.
 * Errors: every err is an absolute error estimate, the linear sum of stored errors
 * (the _err data sets), interpolation error estimates (src/interp; along kd the same
 * rule, 2 |6-node - 8-node Lagrange| at kd and at its cell centre, computed with the
 * slice) and rounding, propagated linearly through the formulas above.  The O(phi^2) truncation of the
 * virial expansion is NOT included.
 *
 * Conventions as in ewdls_status.h: int status, results through pointers, one-line
 * messages, never abort.  Thread safety: a table holds a quadrature workspace, the
 * self-part cache, the kd slice and the kd slices read so far, which the eval functions change
 * (so they take a non-const table; the self part is kept for the last kd, and the five
 * /h2 plans of a point share one located point, ewdls_interp_locate): use one table per thread; ewdls_gamma_axis and
 * ewdls_gamma_table_what only read it.  An evaluation at a kd whose slices were not read
 * yet reads them through HDF5, which the serial HDF5 build allows from one thread at a
 * time: tables used by concurrent threads need those reads serialised (or one
 * evaluation per table at each kd they will use, before the threads start).
 */
#ifndef EWDLS_GAMMA_H
#define EWDLS_GAMMA_H

#include <stddef.h>

#include "ewdls_db.h"
#include "ewdls_status.h"

/* What ewdls_gamma_table_load loads (bit flags). */
#define EWDLS_GAMMA_SELF 1u /* /g2 (G2); G1 needs no table (see above) */
#define EWDLS_GAMMA_DIST 2u /* the /h2 group: H_par, H_perp, H_I, H_R, S2_dist (+ _err) */
#define EWDLS_GAMMA_ALL (EWDLS_GAMMA_SELF | EWDLS_GAMMA_DIST)
/* With EWDLS_GAMMA_DIST: do not read the /h2 error data sets (half of the /h2 bytes) —
 * for queries that print no errors.  The distinct parts' err then holds only the
 * interpolation estimate, not the stored errors. */
#define EWDLS_GAMMA_VALUES_ONLY 4u
/* With EWDLS_GAMMA_DIST: read only /h2/S2_dist (a fifth of the /h2 bytes), for queries
 * of the structure factor alone.  ewdls_gamma_eval_dist then gives NaN for the four H
 * components; ewdls_gamma_eval, and ewdls_gamma_dist_scaled and ewdls_gamma_isosbestic
 * of an H component, refuse with EWDLS_EINVAL.  S2_dist itself is the same to the bit. */
#define EWDLS_GAMMA_S2_ONLY 8u
/* With EWDLS_GAMMA_DIST: values only, for queries that print no errors at all (CSV, JSON
 * without --errors): implies EWDLS_GAMMA_VALUES_ONLY, and no error estimate is computed for
 * the distinct parts (the kd collapse skips the 8-node reference and the stored errors, the
 * 2-D plans carry no errors, evaluation uses the spline's rule alone).  Every err that
 * depends on the distinct parts (their own, gamma2, gamma, s2, sw) is then NaN; the self
 * part keeps its errors (per kd; G1's error chooses its path).  Every value is bitwise
 * that of the full path (tests/test_gamma.c). */
#define EWDLS_GAMMA_NO_ESTIMATES 16u
/* With EWDLS_GAMMA_DIST: keep every kd slice read from the start, for evaluations at several
 * kd (each slice is then read once).  Without it the first kd's window is read through a
 * scratch buffer and not kept (a query at one kd touches a fifth of the memory), and the
 * table keeps slices from its second kd on (so the first window may be read twice).  Values
 * are the same to the bit either way. */
#define EWDLS_GAMMA_KEEP_SLICES 32u

typedef struct ewdls_gamma_table ewdls_gamma_table;

/* Load what `what` asks for from db and build the interpolation plans into *t (the
 * constructor: status and out-pointer; *t = NULL on failure, with the message set:
 * EWDLS_EFORMAT: a data set is missing or has an inconsistent shape or axes;
 * EWDLS_EINVAL: bad flags; EWDLS_ENOMEM).  The database may be closed afterwards. */
int ewdls_gamma_table_load(const ewdls_db *db, unsigned what, ewdls_gamma_table **t);
void ewdls_gamma_table_free(ewdls_gamma_table *t); /* NULL allowed */

/* The flags the table was loaded with. */
unsigned ewdls_gamma_table_what(const ewdls_gamma_table *t);

/* A hint: the evaluations that follow have qperp in [lo, hi] (of the stored grid; a range
 * beyond it is clipped to it).  The /h2 plans of a kd slice are then built on the Q_perp
 * nodes those points read only (ewdls_interp_plan_alloc_window: 6 of the 101 mirrored nodes
 * of the shipped grid for one qperp), and the kd collapse computes its error estimate on
 * those rows only: about half the cost of a slice (docs/query.md "Cost").  Every result is
 * bitwise that of a table without the hint; a point outside [lo, hi] is evaluated all the
 * same, from a slice built on the whole grid.  A new hint replaces the old one.
 * EWDLS_EINVAL for NaN, lo > hi or a table without EWDLS_GAMMA_DIST. */
int ewdls_gamma_table_qperp_range(ewdls_gamma_table *t, double lo, double hi);

/* Self-diffusion and first-order parts at kd (needs EWDLS_GAMMA_SELF). */
typedef struct {
  ewdls_result s1, s2_self;              /* 1 */
  ewdls_result g1_par, g1_perp;          /* D0: G1 = <f>_kappa */
  ewdls_result g2_par, g2_perp;          /* D0 per phi */
  ewdls_result h1_par, h1_perp;          /* mu0: H1 = S1 G1 */
  ewdls_result h2self_par, h2self_perp;  /* mu0 per phi: S1 G2 + G1 S2_self */
} ewdls_gamma_self;

int ewdls_gamma_eval_self(ewdls_gamma_table *t, double kd, ewdls_gamma_self *out);

/* Distinct parts at (kd, qpar, qperp) (needs EWDLS_GAMMA_DIST); per unit phi. */
typedef struct {
  ewdls_result h_par, h_perp, h_i, h_r; /* mu0: H2_dist components (H_I = 2 Im H_zx, H_R = 2 Re H_xz) */
  ewdls_result s2_dist;                 /* 1 */
} ewdls_gamma_dist;

int ewdls_gamma_eval_dist(ewdls_gamma_table *t, double kd, double qpar, double qperp,
                          ewdls_gamma_dist *out);

/* Everything (needs EWDLS_GAMMA_ALL).  0 <= phi < 0.5 (EWDLS_EDOM otherwise; the
 * virial approximation itself is known to fail above phi ~ 0.25, Liu et al. 2015, which
 * the caller should tell the user). */
typedef struct {
  ewdls_result gamma1, gamma2, gamma; /* D0/d^2 (gamma2 per phi) */
  ewdls_result s2, sw;                /* S2 = S2_self + S2_dist; Sw = S1 + phi S2 */
  ewdls_gamma_self self;
  ewdls_gamma_dist dist;
} ewdls_gamma_parts;

int ewdls_gamma_eval(ewdls_gamma_table *t, double kd, double qpar, double qperp, double phi,
                     ewdls_gamma_parts *out);

/* Range [lo, hi] and node count of the stored /h2 axes (needs EWDLS_GAMMA_DIST):
 * axis 0 = kd, 1 = qperp (lo = -hi when the axis starts at 0: symmetric), 2 = qpar.
 * Range of the /g2 kd axis: axis = -1 (needs EWDLS_GAMMA_SELF). */
int ewdls_gamma_axis(const ewdls_gamma_table *t, int axis, double *lo, double *hi, size_t *n);

/* ---- isosbestic points (docs/derivations/gamma.md §4) ------------------------- */

typedef enum {
  EWDLS_GAMMA_Q_S = 0, /* S_w/S_self: zero of S2_dist */
  EWDLS_GAMMA_Q_H_PAR, /* H_par/H_par,self: zero of H2dist_par */
  EWDLS_GAMMA_Q_H_PERP,
  EWDLS_GAMMA_Q_H_I, /* no self part: the zero of H_I itself (see below) */
  EWDLS_GAMMA_Q_H_R,
  EWDLS_GAMMA_NQ
} ewdls_gamma_quantity;

/* Short name of a quantity ("S", "H_par", ...). */
const char *ewdls_gamma_quantity_name(ewdls_gamma_quantity q);

typedef enum { EWDLS_GAMMA_SCAN_QPAR = 0, EWDLS_GAMMA_SCAN_QPERP = 1 } ewdls_gamma_scan;

typedef struct {
  int found;        /* 1: a crossing was found, x valid */
  ewdls_result x;   /* crossing (qpar or qperp); err = interpolant error / |slope| + root tolerance */
  double peak;      /* the first structure peak it lies right of (scan coordinate), NaN if none */
  const char *note; /* why none was found (static string), NULL if found */
} ewdls_gamma_crossing;

/* The isosbestic point of quantity q at kd along a scan of qpar (fixed = qperp) or
 * qperp (fixed = qpar) over the stored grid: the first zero of the distinct part right
 * of its first structure peak (the first local maximum with a positive value, scanning
 * from the low end; for H_I, H_R, which have no self part, the first local maximum of
 * their modulus), bracketed on the interpolant and refined by Brent's method
 * (gsl_root_fsolver_brent).  Needs EWDLS_GAMMA_DIST.  No crossing in the grid is not
 * an error: found = 0 with a note. */
int ewdls_gamma_isosbestic(ewdls_gamma_table *t, double kd, ewdls_gamma_scan scan, double fixed,
                           ewdls_gamma_quantity q, ewdls_gamma_crossing *out);

/* The distinct part of quantity q divided by S1 (what the plans interpolate), for
 * plots and scans: value only, no error estimate.  Needs EWDLS_GAMMA_DIST. */
int ewdls_gamma_dist_scaled(ewdls_gamma_table *t, ewdls_gamma_quantity q, double kd, double qpar,
                            double qperp, double *val);

#endif
