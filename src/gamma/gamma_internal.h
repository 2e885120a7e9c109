/* gamma_internal.h: the table structure shared by gamma.c and isosbestic.c (not public). */
#ifndef EWDLS_GAMMA_INTERNAL_H
#define EWDLS_GAMMA_INTERNAL_H

#include "ewdls_gamma.h"
#include "ewdls_interp.h"

struct ewdls_average_workspace;

/* Most kd nodes of an /h2 table (the generator writes 21): the slice weights live on the
 * stack. */
#define EWDLS_GAMMA_MAX_KD 1024

/* The /h2 plans, in this order. */
enum dist_index { DIST_HPAR = 0, DIST_HPERP, DIST_HI, DIST_HR, DIST_S2, DIST_N };

/* The self part of the last kd asked for (G1: one direct quadrature per kd on older
 * files, ewdls_gamma.h; the rest: interpolants and closed forms, the same at every point of
 * a scan). */
typedef struct {
  int valid;
  double kd;
  ewdls_gamma_self v;
} self_cache;

/* The /h2 tables at one kd: collapsed along kd with the local 6-node Lagrange stencil in
 * ln kd (docs/derivations/kd-stencil.md), as 2-D plans over (qperp, qpar) whose "stored"
 * errors carry the propagated stored errors and the kd-axis interpolation estimate
 * (gamma.c, docs/derivations/gamma.md §5). */
typedef struct {
  int valid;
  double kd;
  int windowed;      /* the plans hold the Q_perp nodes of [wlo, whi] only (the hint, ewdls_gamma.h) */
  double wlo, whi;
  ewdls_interp_plan *plan[DIST_N];
  /* A Q_par scan at one Q_perp: the plans' lines at that qperp (ewdls_interp_line, bitwise
   * the plans' own evaluation), built when a second point in a row has the same qperp. */
  ewdls_interp_line *line[DIST_N];
  int have_line, seen;
  double line_qperp, last_qperp;
} dist_slice;

struct ewdls_gamma_table {
  unsigned what;
  ewdls_interp_plan *g2[2];          /* G2_par, G2_perp over kd (LOG) */
  ewdls_interp_plan *g1[2];          /* G1_par, G1_perp over kd (LOG); NULL: not in the file */
  double *node[3];                   /* stored /h2 axes kd, qperp, qpar */
  size_t n[3];
  int qperp_sym;                     /* the qperp axis starts at 0: symmetry used */
  double *val[DIST_N], *err[DIST_N]; /* /h2 data and errors divided by S1, [kd][qperp][qpar]; slice a
                                      * filled when have[a] (read on first use) */
  unsigned char *have;               /* n[0] flags */
  unsigned slices_built;             /* kd slices built so far: the first streams its window (gamma.c) */
  ewdls_db *db;                      /* our own handle on the file (ewdls_db_reopen) for those reads */
  ewdls_interp_plan *kd_range;       /* 1-D plan over the kd nodes: its range check only */
  struct ewdls_average_workspace *avg;
  self_cache *cache;                 /* changed by the eval functions: one table per thread */
  dist_slice *slice;                 /* likewise, as are val, err and have */
  int have_range;                    /* ewdls_gamma_table_qperp_range: the hint [qperp_lo, qperp_hi] */
  double qperp_lo, qperp_hi;
};

/* All /h2 quantities divided by S1 at one point, with errors. */
int gamma_dist_scaled_all(ewdls_gamma_table *t, double kd, double qpar, double qperp,
                          ewdls_result out[DIST_N]);

/* The 2-D plans (qperp, qpar) of the slice at kd (built on first use) for a point at qperp:
 * plans on the hint's window when qperp lies in it (ewdls_gamma_table_qperp_range), else (NaN:
 * any qperp) on the whole grid. */
int gamma_slice(ewdls_gamma_table *t, double kd, double qperp, ewdls_interp_plan *const **plans);

/* 1 if the /h2 data set of plan i is loaded (all of them unless EWDLS_GAMMA_S2_ONLY). */
static inline int gamma_has_quantity(const ewdls_gamma_table *t, int i) {
  return !(t->what & EWDLS_GAMMA_S2_ONLY) || i == DIST_S2;
}

/* The plan holding quantity q. */
static inline int gamma_plan_of(ewdls_gamma_quantity q) {
  static const int map[EWDLS_GAMMA_NQ] = {DIST_S2, DIST_HPAR, DIST_HPERP, DIST_HI, DIST_HR};
  return map[q];
}

#endif
