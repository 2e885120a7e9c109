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
 * adds up over the far volume), for 1 min less of a 15 min build; an order chosen per
 * sample from an a priori envelope of its step (order 6 beyond |r12| = 57.6, commit
 * ce8053a) did not pay either: the far volume's weights grow like s^3, and at the largest
 * gaps it moved Delta by 60-80 % of its estimate (docs/generator.md). */
int samples_order(double z1, double z2, double rho, int L);
/* The embedded lower order of the distinct part's truncation-error estimate for a sample
 * of order `order`: order - 2, but order - 1 at the far tier's order 4 (order 2 would
 * overstate its error by orders of magnitude). */
int samples_order_lower(int order);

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
