/* samples.h: the "mobilities" step of the generator's data flow: evaluate the
 * two-sphere-plus-wall mobility at a list of (configuration, order) samples, reusing
 * the mobility-sample cache (src/cache/ewdls_cache.h), on OpenMP threads, for one
 * shard of the work list, saving the cache as it goes (the checkpoint of --resume). */
#ifndef SAMPLES_H
#define SAMPLES_H

#include <stddef.h>

#include "ewdls_cache.h"

typedef struct {
  ewdls_cache *cache;    /* samples found here are reused; new ones are inserted */
  const char *save_path; /* cache file rewritten (atomically) every SAVE_INTERVAL and at the end; may be NULL */
  int nthreads;
  int shard_i, shard_n;  /* compute only samples with index % shard_n == shard_i (shard_n = 1: all) */
  size_t computed, reused; /* counters, summed over calls */
} samples_ctx;

/* out[i] = the sample keys[i] for every i that is cached or in this shard; *complete
 * = 1 if every sample is available (always, unless sharded).  Bitwise independent of
 * nthreads and of the shard split (each sample is one independent solve).  Progress
 * on stderr under the name `stage`. */
int samples_run(samples_ctx *ctx, const char *stage, size_t n, const ewdls_cache_key *keys, ewdls_cache_value *out,
                int *complete);

/* Save the cache to ctx->save_path now (no-op without a path). */
int samples_save(samples_ctx *ctx);

#endif
