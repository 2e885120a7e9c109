/* samples.h: the "mobilities" step of the generator's data flow: evaluate the
 * two-sphere-plus-wall mobility at a list of (configuration, order) samples, reusing
 * the mobility-sample cache (src/cache/ewdls_cache.h), on OpenMP threads, for one
 * shard of the work list, saving the cache as it goes (the checkpoint of --resume). */
#ifndef SAMPLES_H
#define SAMPLES_H

#include <math.h>
#include <stddef.h>

#include "ewdls_cache.h"
#include "steps.h"

/* Orders by configuration, the distinct part's rule (docs/generator.md "Orders by
 * configuration"): L for close pairs (|r12| < 6), fewer for well separated spheres, where
 * the multipole series converges geometrically.  The self part keeps L everywhere: with
 * this rule its error estimates doubled (the order step 4 -> 3 of its many far samples
 * adds up over the far volume), for 1 min less of a 15 min build. */
int samples_order(double z1, double z2, double rho, int L);
/* The embedded lower order of the distinct part's truncation-error estimate for a sample
 * of order `order`: order - 2, but order - 1 at the far tier's order 4 (order 2 would
 * overstate its error by orders of magnitude). */
int samples_order_lower(int order);

/* The self part's order by error estimate (docs/generator.md "Orders by configuration"):
 * an a priori envelope of the embedded order step |mu(L') - mu(L' - 2)| (units mu0) in
 * the self part's quantities, the mu11 combinations (xx + yy)/2 and zz, of a sample at
 * centre distance s >= SAMPLES_STEP_SMIN (units a), whatever the heights (z >= 1):
 *   step(L', s) <= SAMPLES_STEP6_A (s / 10)^-SAMPLES_STEP6_P   for L' >= 6.
 * The worst case is sphere 2 at the wall below sphere 1, where the convergence in L is
 * algebraic and the step falls off like s^-4 (the largest steps at s = 8.6, 12.3, 30.8,
 * 62.6: 7.6e-7, 4.5e-7, 6.8e-9, 4.0e-10, at (z1, z2, rho) = (4, 1.12, 8.1), (10, 1.008,
 * 8.4), (30, 1.024, 10.4), (60, 1.048, 21.2)).  Calibrated once as the upper envelope of the
 * steps at the self part's coarse standard nodes (rule (8, 8, 8)) of z1 = 1.05, 2, 4,
 * 10, 30, 60 (all nodes with s >= 8) and 120, 201 (s >= 40), 616 nodes, the command in
 * docs/generator.md: the largest step (s / 10)^4 is 1.04e-6 (z1 = 10, z2 = 1.008,
 * s = 12.3), 0.65-0.96e-6 at z1 = 30-201; A = 1.1e-6 leaves 5 %.  Higher orders step
 * less (the L' = 8 steps there are 5-1000x below the L' = 6 ones), so the L' = 6
 * envelope bounds them too.  It does not bound mu12, whose far steps are set by the
 * near-wall sphere's own slowly converging multipoles (up to 1e-6 at s = 29 with a sphere
 * at the wall): the distinct part keeps its tiers (samples_order). */
#define SAMPLES_STEP_SMIN 8.0
#define SAMPLES_STEP6_A 1.1e-6
#define SAMPLES_STEP6_P 4.0
/* The per-sample tolerance on that predicted step (units mu0): at or below it a self-part
 * sample is solved two orders lower (never below 6, so that its embedded lower order
 * stays >= 4).  1e-9 is 1e-4 of the smallest integrated order-8 step of the standard self
 * part's coarse rules at the calibration heights (sum over a rule's nodes of w |mu(8) -
 * mu(6)|: 1.3e-5 at z1 = 10, up to 5.4e-4 at z1 = 1.05); it is reached at
 * s* = 10 (1.1e-6 / 1e-9)^(1/4) = 57.6. */
#define SAMPLES_STEP_TOL 1e-9
#define SAMPLES_ORDER_MIN_CHOSEN 6

/* The predicted step of order L' (>= 6) at centre distance s (units a); +inf below
 * SAMPLES_STEP_SMIN, where the envelope is not calibrated. */
static inline double samples_step_bound(int order, double s) {
  (void)order; /* the L' = 6 envelope bounds every L' >= 6 (see above) */
  if (!(s >= SAMPLES_STEP_SMIN)) return HUGE_VAL;
  return SAMPLES_STEP6_A * pow(s / 10.0, -SAMPLES_STEP6_P);
}

/* The order for a self-part sample requested at order L at centre distance s: L - 2 if
 * that is >= SAMPLES_ORDER_MIN_CHOSEN and its predicted step is below SAMPLES_STEP_TOL,
 * else L.  One step down only: the tolerance is derived from the standard preset's
 * order-8 estimates, and a higher preset's own estimates are smaller; one step down its
 * far samples' steps are those of order >= 8, 5-1000x below the order-6 envelope. */
static inline int samples_order_chosen(int order, double s) {
  const int l = order - 2;
  return l >= SAMPLES_ORDER_MIN_CHOSEN && samples_step_bound(l, s) <= SAMPLES_STEP_TOL ? l : order;
}

/* The sample of configuration (z1 <= z2, rho) (units a) at order `order` with the embedded
 * lower order order_low (ewdls_pair_mobility_embedded; 0: none).  The sphere-sphere
 * lubrication correction is left out (wall_only) where it is smaller than the sample's own
 * truncation-error estimate: at |r12| >= SAMPLES_SS_LUB_RMAX and order <=
 * SAMPLES_SS_LUB_LMAX.  There it moves mu12 by <= 4.4e-8 (at |r12| = 6, falling off fast
 * with |r12|), while the order step |mu(order) - mu(order_low)| that enters every error
 * estimate is 13x or more larger and also larger than the sample's whole error against
 * L = 24 with both corrections (docs/hydrodynamics.md "Embedded lower order"); at higher
 * orders the step is smaller than the correction, so it stays. */
#define SAMPLES_SS_LUB_RMAX 6.0
#define SAMPLES_SS_LUB_LMAX 4
static inline ewdls_cache_key samples_key(double z1, double z2, double rho, int order, int order_low) {
  const int wall_only = hypot(rho, z2 - z1) >= SAMPLES_SS_LUB_RMAX && order <= SAMPLES_SS_LUB_LMAX;
  return (ewdls_cache_key){z1, z2, rho, order, order_low, wall_only};
}

/* A self-part sample requested at the preset's order (order_low: 0 for the fine rule,
 * order - 2 for the coarse one): samples_key at samples_order_chosen(order, |r12|), with
 * the lower order as far below it as asked, so that the stored estimate (the embedded
 * step) is the one the choice bounded. */
static inline ewdls_cache_key samples_key_self(double z1, double z2, double rho, int order, int order_low) {
  const int l = samples_order_chosen(order, hypot(rho, z2 - z1));
  return samples_key(z1, z2, rho, l, order_low ? l - (order - order_low) : 0);
}

/* --dry-run: what a run would solve, by stage and order, and what it would cost. */
#define SAMPLES_DRY_ROWS 32
typedef struct {
  char stage[32];
  int order;
  size_t n, cached, todo;  /* samples of this stage and order; found in the cache; to solve */
  double sec_per_sample;   /* CPU seconds per solve on one thread, from the calibration */
  size_t ncal;             /* solves timed for it */
} samples_dry_row;
typedef struct {
  samples_dry_row row[SAMPLES_DRY_ROWS];
  int nrow;
  double setup_sec; /* one-off: the exact two-sphere tables and one workspace per order */
} samples_dry;

typedef struct {
  ewdls_cache *cache;    /* samples found here are reused; new ones are inserted */
  const char *save_path; /* cache file rewritten (atomically) every SAVE_INTERVAL and at the end; may be NULL */
  int nthreads;
  int shard_i, shard_n;  /* compute only samples with index % shard_n == shard_i (shard_n = 1: all) */
  size_t computed, reused; /* counters, summed over calls */
  samples_dry *dry;      /* non-NULL: count and calibrate instead of solving (*complete = 0) */
  gen_step_sum saves;    /* the periodic saves of the current stage (its time lines, steps.h) */
  struct samples_bg *bg; /* a stage's final save still running in the background, or NULL */
} samples_ctx;

/* out[i] = the sample keys[i] for every i that is cached or in this shard; *complete
 * = 1 if every sample is available (always, unless sharded).  Bitwise independent of
 * nthreads and of the shard split (each sample is one independent solve).  Progress
 * on stderr under the name `stage`. */
int samples_run(samples_ctx *ctx, const char *stage, size_t n, const ewdls_cache_key *keys, ewdls_cache_value *out,
                int *complete);

/* Print the dry run's table (stdout) for a run on nthreads threads. */
void samples_dry_print(const samples_dry *d, int nthreads);

/* Save the cache to ctx->save_path now (no-op without a path). */
int samples_save(samples_ctx *ctx);

/* The final save of a mobility stage runs on a thread of its own, overlapping what
 * follows (the distinct part's plan after the self part; the H2 integrals, the kd stages
 * after the distinct part), since nothing inserts into the cache until the next
 * samples_run, which waits for it first.  samples_save_wait joins it (no-op if none
 * runs): its status (a failed save: the message naming the file), and its time lines
 * (steps.h: the save itself "in the background", not counted towards the run's sum,
 * and the wait for it).  Callers wait before they touch ctx->cache or end. */
int samples_save_wait(samples_ctx *ctx);

#endif
