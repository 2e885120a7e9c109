/* ewdls_cache.h: the mobility-sample cache of the generator.
 *
 * Every two-sphere-plus-wall mobility the generator evaluates is a sample: the key is
 * the configuration (z1, z2, rho in units of a, sphere 1 at (0, 0, z1), sphere 2 at
 * (rho, 0, z2)), the multipole order L, the embedded lower order (ewdls_pair_mobility_embedded;
 * 0 for none) and the lubrication corrections applied; the value is dmu11 (the neighbour's
 * part of sphere 1's self-mobility, mu11 - mu_s(z1), computed directly by the solver; what the
 * self part integrates) and mu12 at both orders (units mu0, ewdls_pair_result).  A cache belongs to one solver (EWDLS_PAIR_SOLVER_ID of
 * ewdls_pair.h: a change of the hydrodynamics changes the id, so stale samples are
 * never reused).  Keys match bitwise: the generator's quadrature rules produce the
 * same doubles on every run, so a rerun with unchanged hydrodynamics finds every
 * sample and only redoes the integrals.
 *
 * Exact merging (shards): entries are kept sorted by key when saved, so the file
 * written for a set of entries does not depend on the order in which they were
 * inserted or on how the work was split; two entries with the same key must be
 * bitwise identical (the solver is deterministic), otherwise merging fails with
 * EWDLS_EFAILED, naming the configuration.
 *
 * Concurrent writers (several runs sharing one --cache): a save never loses another
 * writer's samples.  ewdls_cache_update takes an exclusive fcntl(2) lock on the file
 * path + ".lock" (created if missing, left in place; the kernel releases the lock when
 * the process ends, also on kill -9) only for the commit itself: it reads the samples on
 * disk, merges them into c, writes the union atomically and releases the lock.  A
 * writer waits at most for another writer's commit (seconds), never for its run.
 * Readers (ewdls_cache_load) take no lock and never wait: they read the complete file
 * that is there (the old or the new one, docs/database.md "Atomic writing").
 *
 * File: an HDF5 database of docs/database.md's conventions (atomic write, checksums,
 * provenance) with group /cache: attribute "solver", axes /cache/index (n),
 * /cache/key_field (6: z1, z2, rho, order, order_low, wall_only), /cache/value_field (36:
 * dmu11, mu12, dmu11_low, mu12_low, row-major), data /cache/key [n][6] and /cache/mu [n][36].
 */
#ifndef EWDLS_CACHE_H
#define EWDLS_CACHE_H

#include <stddef.h>

#include "ewdls_status.h"

typedef struct {
  double z1, z2, rho; /* units a */
  int order;          /* multipole order L */
  int order_low;      /* 0: none; 1..L-1: also the embedded order of ewdls_pair_mobility_embedded */
  int wall_only;      /* 0: both lubrication corrections (EWDLS_PAIR_LUB_ALL); 1: sphere-wall only (LUB_WALL) */
} ewdls_cache_key;

typedef struct {
  double dmu11[3][3], mu12[3][3];         /* at order L, units mu0 (dmu11 of ewdls_pair_result) */
  double dmu11_low[3][3], mu12_low[3][3]; /* at order_low (zero when order_low = 0) */
} ewdls_cache_value;

typedef struct ewdls_cache ewdls_cache;

/* An empty cache for the solver `solver_id` (copied) in *c, or *c = NULL and
 * EWDLS_EINVAL (NULL id) or EWDLS_ENOMEM, message set. */
int ewdls_cache_alloc(const char *solver_id, ewdls_cache **c);
void ewdls_cache_free(ewdls_cache *c);

size_t ewdls_cache_size(const ewdls_cache *c);
const char *ewdls_cache_solver(const ewdls_cache *c);

/* 1 and *v filled if key is present, else 0.  Thread-safe against other lookups. */
int ewdls_cache_lookup(const ewdls_cache *c, const ewdls_cache_key *key, ewdls_cache_value *v);

/* Add an entry; an existing equal entry is a no-op, a different value for the same key
 * EWDLS_EFAILED; a key with a non-finite coordinate, an order outside 1..1000, an
 * order_low outside 0..order-1 or a wall_only other than 0, 1, or a non-finite value,
 * EWDLS_EINVAL.  Not thread-safe: callers serialise inserts. */
int ewdls_cache_insert(ewdls_cache *c, const ewdls_cache_key *key, const ewdls_cache_value *v);

/* Merge the entries of the cache file `path` into c.  EWDLS_EIO if it does not exist
 * or cannot be read, EWDLS_EFORMAT if it is not a cache file or holds a non-finite key
 * or value (NaN, inf), EWDLS_EINVAL (message naming both ids) if it belongs to another
 * solver, EWDLS_EFAILED on a conflict.  Takes no lock. */
int ewdls_cache_load(ewdls_cache *c, const char *path);

/* Write all entries, sorted by key, atomically to `path` with the provenance given
 * (program, version, commit), replacing what is there (under the lock of path +
 * ".lock", so that it does not interleave with an update).  An empty cache writes
 * nothing and succeeds. */
int ewdls_cache_save(const ewdls_cache *c, const char *path, const char *program, const char *version,
                     const char *commit);

/* Under the lock (see above): merge the samples of the file `path` (if it exists) into
 * c, then write the union as ewdls_cache_save does.  A file of another solver is stale
 * and replaced; a conflict (EWDLS_EFAILED), an unreadable (EWDLS_EIO) or corrupted
 * (EWDLS_EFORMAT) file is an error, and the file is left as it is.  EWDLS_EIO if the
 * lock file cannot be created or locked. */
int ewdls_cache_update(ewdls_cache *c, const char *path, const char *program, const char *version,
                       const char *commit);

#endif
