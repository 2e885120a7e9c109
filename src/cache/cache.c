/* cache.c: the mobility-sample cache (ewdls_cache.h): an open-addressing hash table of
 * (configuration, orders, lubrication) -> (dmu11, mu12 at both orders), stored in an HDF5 file through src/db. */
#define _POSIX_C_SOURCE 200809L /* strdup, fcntl locks */
#include "ewdls_cache.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ewdls_db.h"

#define NKEY 6
#define NVAL 36
/* Valid multipole orders of a key (a sanity bound: the solver's orders are far below). */
#define ORDER_MAX 1000

typedef struct {
  ewdls_cache_key k;
  ewdls_cache_value v;
} entry;

/* Which file a path names now: device, inode, size and both time stamps (ns).  A save
 * replaces the file by a rename, so the next writer's file has another inode or other
 * times; equal identities mean the same file, untouched. */
typedef struct {
  dev_t dev;
  ino_t ino;
  off_t size;
  struct timespec mtim, ctim;
} file_id;

/* The file that c last wrote, or loaded (sync_path: its path, NULL if none): c holds
 * every entry of it as long as that file is unchanged (entries are never removed), and
 * exactly its entries while c->n == sync_n.  An update of that path finds it unchanged
 * under the lock and skips reading it back (about 12 % of a save's CPU time, the load in
 * tests/bench/bench_cache.c; docs/accuracy.md §5 "Where the time goes"), or skips the
 * save altogether when nothing was added (a rerun on a full cache). */
#define SYNC_NONE ((size_t)-1)

struct ewdls_cache {
  char *solver;
  entry *e;     /* entries in insertion order */
  size_t n, cap;
  size_t *slot; /* hash slots: entry index + 1, 0 = empty; nslot a power of two */
  size_t nslot;
  char *sync_path;
  file_id sync_id;
  size_t sync_n; /* c->n when c held exactly the file's entries, else SYNC_NONE */
};

static int file_id_get(const char *path, file_id *id) {
  struct stat st;
  if (stat(path, &st) != 0) return 0;
  *id = (file_id){st.st_dev, st.st_ino, st.st_size, st.st_mtim, st.st_ctim};
  return 1;
}

static int file_id_eq(const file_id *a, const file_id *b) {
  return a->dev == b->dev && a->ino == b->ino && a->size == b->size && a->mtim.tv_sec == b->mtim.tv_sec &&
         a->mtim.tv_nsec == b->mtim.tv_nsec && a->ctim.tv_sec == b->ctim.tv_sec && a->ctim.tv_nsec == b->ctim.tv_nsec;
}

/* Remember path (identity id) as c's synced file; n: c->n if c holds exactly its entries,
 * else SYNC_NONE.  Out of memory only forgets (the next update reads the file again). */
static void sync_set(ewdls_cache *c, const char *path, const file_id *id, size_t n) {
  if (!c->sync_path || strcmp(c->sync_path, path) != 0) {
    free(c->sync_path);
    c->sync_path = strdup(path);
  }
  c->sync_id = *id;
  c->sync_n = c->sync_path ? n : SYNC_NONE;
}

/* 1 if the file at path is c's synced file, unchanged (id: its identity now). */
static int sync_unchanged(const ewdls_cache *c, const char *path, const file_id *id) {
  return c->sync_path && strcmp(c->sync_path, path) == 0 && file_id_eq(&c->sync_id, id);
}

/* splitmix64 finaliser (Steele, Lea & Flood 2014): mixes the key's bit patterns. */
static uint64_t mix(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static uint64_t key_hash(const ewdls_cache_key *k) {
  uint64_t h = mix(bits(k->z1));
  h = mix(h ^ bits(k->z2));
  h = mix(h ^ bits(k->rho));
  h = mix(h ^ (uint64_t)(unsigned)k->order);
  return mix(h ^ ((uint64_t)(unsigned)k->order_low << 1 | (uint64_t)(k->wall_only != 0)));
}

static int key_eq(const ewdls_cache_key *a, const ewdls_cache_key *b) {
  return bits(a->z1) == bits(b->z1) && bits(a->z2) == bits(b->z2) && bits(a->rho) == bits(b->rho) &&
         a->order == b->order && a->order_low == b->order_low && a->wall_only == b->wall_only;
}

/* Total order on keys for the sorted file: z1, z2, rho, order, order_low, wall_only. */
static int key_cmp(const void *pa, const void *pb) {
  const ewdls_cache_key *a = &((const entry *)pa)->k, *b = &((const entry *)pb)->k;
  if (a->z1 != b->z1) return a->z1 < b->z1 ? -1 : 1;
  if (a->z2 != b->z2) return a->z2 < b->z2 ? -1 : 1;
  if (a->rho != b->rho) return a->rho < b->rho ? -1 : 1;
  if (a->order != b->order) return (a->order > b->order) - (a->order < b->order);
  if (a->order_low != b->order_low) return (a->order_low > b->order_low) - (a->order_low < b->order_low);
  return (a->wall_only > b->wall_only) - (a->wall_only < b->wall_only);
}

int ewdls_cache_alloc(const char *solver_id, ewdls_cache **out) {
  *out = NULL;
  if (!solver_id) return ewdls_status_set(EWDLS_EINVAL, "ewdls_cache_alloc: NULL solver id");
  ewdls_cache *c = calloc(1, sizeof *c);
  if (c) c->solver = strdup(solver_id);
  if (c) c->nslot = 1024;
  if (c) c->slot = calloc(c->nslot, sizeof *c->slot);
  if (c) c->sync_n = SYNC_NONE;
  if (!c || !c->solver || !c->slot) {
    ewdls_cache_free(c);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the mobility cache");
  }
  *out = c;
  return EWDLS_SUCCESS;
}

void ewdls_cache_free(ewdls_cache *c) {
  if (!c) return;
  free(c->solver);
  free(c->e);
  free(c->slot);
  free(c->sync_path);
  free(c);
}

size_t ewdls_cache_size(const ewdls_cache *c) { return c ? c->n : 0; }
const char *ewdls_cache_solver(const ewdls_cache *c) { return c ? c->solver : ""; }

static size_t find_slot(const ewdls_cache *c, const ewdls_cache_key *k) {
  size_t m = c->nslot - 1, i = (size_t)key_hash(k) & m;
  while (c->slot[i] && !key_eq(&c->e[c->slot[i] - 1].k, k)) i = (i + 1) & m;
  return i;
}

int ewdls_cache_lookup(const ewdls_cache *c, const ewdls_cache_key *key, ewdls_cache_value *v) {
  if (!c || !key) return 0;
  size_t i = find_slot(c, key);
  if (!c->slot[i]) return 0;
  if (v) *v = c->e[c->slot[i] - 1].v;
  return 1;
}

static int grow(ewdls_cache *c) {
  size_t ns = c->nslot * 2;
  size_t *s = calloc(ns, sizeof *s);
  if (!s) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the mobility cache");
  free(c->slot);
  c->slot = s;
  c->nslot = ns;
  for (size_t j = 0; j < c->n; j++) c->slot[find_slot(c, &c->e[j].k)] = j + 1;
  return EWDLS_SUCCESS;
}

static int value_finite(const ewdls_cache_value *v) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (!isfinite(v->dmu11[i][j]) || !isfinite(v->mu12[i][j]) || !isfinite(v->dmu11_low[i][j]) ||
          !isfinite(v->mu12_low[i][j]))
        return 0;
  return 1;
}

int ewdls_cache_insert(ewdls_cache *c, const ewdls_cache_key *key, const ewdls_cache_value *v) {
  if (!c || !key || !v) return ewdls_status_set(EWDLS_EINVAL, "ewdls_cache_insert: NULL argument");
  /* NaN keys would never match (NaN != NaN) and sort nowhere: refuse them */
  if (!isfinite(key->z1) || !isfinite(key->z2) || !isfinite(key->rho) || key->order < 1 || key->order > ORDER_MAX ||
      key->order_low < 0 || key->order_low >= key->order || (key->wall_only != 0 && key->wall_only != 1))
    return ewdls_status_set(EWDLS_EINVAL,
                            "mobility cache: invalid key z1 = %.17g, z2 = %.17g, rho = %.17g, order %d, lower order %d, "
                            "wall_only %d",
                            key->z1, key->z2, key->rho, key->order, key->order_low, key->wall_only);
  if (!value_finite(v))
    return ewdls_status_set(EWDLS_EINVAL,
                            "mobility cache: non-finite mobility at z1 = %.17g, z2 = %.17g, rho = %.17g, order %d",
                            key->z1, key->z2, key->rho, key->order);
  size_t i = find_slot(c, key);
  if (c->slot[i]) {
    if (memcmp(&c->e[c->slot[i] - 1].v, v, sizeof *v) == 0) return EWDLS_SUCCESS;
    return ewdls_status_set(EWDLS_EFAILED,
                            "mobility cache conflict at z1 = %.17g, z2 = %.17g, rho = %.17g, order %d: two different "
                            "values for one configuration (non-deterministic solver or mixed solver versions)",
                            key->z1, key->z2, key->rho, key->order);
  }
  if (c->n == c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 1024;
    entry *e = realloc(c->e, cap * sizeof *e);
    if (!e) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for the mobility cache");
    c->e = e;
    c->cap = cap;
  }
  c->e[c->n].k = *key;
  c->e[c->n].v = *v;
  c->slot[i] = ++c->n;
  if (2 * c->n > c->nslot) return grow(c); /* load factor <= 1/2 */
  return EWDLS_SUCCESS;
}

int ewdls_cache_load(ewdls_cache *c, const char *path) {
  if (!c || !path) return ewdls_status_set(EWDLS_EINVAL, "ewdls_cache_load: NULL argument");
  /* the identity before the file is opened: if a writer replaces it in between, the
   * recorded identity is the old file's, which only makes the next update read again */
  file_id id;
  const int have_id = file_id_get(path, &id);
  const size_t n_before = c->n;
  ewdls_db *db = NULL;
  int s = ewdls_db_open(path, &db);
  if (s) return s;
  char *solver = NULL;
  double *key = NULL, *mu = NULL;
  size_t dk[EWDLS_DB_MAX_RANK], dm[EWDLS_DB_MAX_RANK];
  int rk = 0, rm = 0;
  if (!ewdls_db_has(db, "/cache/key") || !ewdls_db_has(db, "/cache/mu")) {
    s = ewdls_status_set(EWDLS_EFORMAT, "%s is not a mobility cache (no /cache/key, /cache/mu)", path);
    goto done;
  }
  if ((s = ewdls_db_get_attr_string(db, "/cache", "solver", &solver))) goto done;
  if (strcmp(solver, c->solver) != 0) {
    s = ewdls_status_set(EWDLS_EINVAL, "%s holds samples of solver '%s', not of '%s'", path, solver, c->solver);
    goto done;
  }
  if ((s = ewdls_db_read(db, "/cache/key", &key, dk, &rk)) || (s = ewdls_db_read(db, "/cache/mu", &mu, dm, &rm)))
    goto done;
  _Static_assert(sizeof(ewdls_cache_value) == NVAL * sizeof(double), "a value is NVAL doubles");
  if (rk != 2 || rm != 2 || dk[1] != NKEY || dm[1] != NVAL || dk[0] != dm[0]) {
    s = ewdls_status_set(EWDLS_EFORMAT, "%s: /cache/key and /cache/mu have unexpected shapes", path);
    goto done;
  }
  for (size_t i = 0; i < dk[0] && !s; i++) {
    const double *k = key + i * NKEY, *m = mu + i * NVAL;
    if (!(k[3] >= 1 && k[3] <= ORDER_MAX && k[3] == floor(k[3]) && k[4] >= 0 && k[4] < k[3] &&
          k[4] == floor(k[4]) && (k[5] == 0 || k[5] == 1))) {
      s = ewdls_status_set(EWDLS_EFORMAT, "%s: entry %zu has order %g, lower order %g, wall_only %g", path, i, k[3],
                           k[4], k[5]);
      break;
    }
    ewdls_cache_key kk = {k[0], k[1], k[2], (int)k[3], (int)k[4], (int)k[5]};
    ewdls_cache_value v;
    memcpy(&v, m, sizeof v);
    if (!isfinite(kk.z1) || !isfinite(kk.z2) || !isfinite(kk.rho) || !value_finite(&v)) {
      s = ewdls_status_set(EWDLS_EFORMAT, "%s: entry %zu has a non-finite key or value (z1 = %.17g, z2 = %.17g, "
                           "rho = %.17g)", path, i, kk.z1, kk.z2, kk.rho);
      break;
    }
    s = ewdls_cache_insert(c, &kk, &v);
  }
  if (!s && have_id) sync_set(c, path, &id, n_before == 0 ? c->n : SYNC_NONE);
done:
  free(solver);
  free(key);
  free(mu);
  ewdls_db_close(db);
  return s;
}

/* Write c to path (no lock). */
static int write_file(const ewdls_cache *c, const char *path, const char *program, const char *version,
                      const char *commit) {
  const size_t n = c->n;
  if (n == 0) return EWDLS_SUCCESS;
  entry *e = malloc(n * sizeof *e);
  double *key = malloc(n * NKEY * sizeof *key), *mu = malloc(n * NVAL * sizeof *mu);
  double *index = malloc(n * sizeof *index), kf[NKEY], vf[NVAL];
  ewdls_db_writer *w = NULL;
  int s = EWDLS_SUCCESS;
  if (!e || !key || !mu || !index) {
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory saving the mobility cache");
    goto done;
  }
  memcpy(e, c->e, n * sizeof *e);
  qsort(e, n, sizeof *e, key_cmp);
  for (size_t i = 0; i < n; i++) {
    double *k = key + i * NKEY, *m = mu + i * NVAL;
    k[0] = e[i].k.z1, k[1] = e[i].k.z2, k[2] = e[i].k.rho, k[3] = e[i].k.order;
    k[4] = e[i].k.order_low, k[5] = e[i].k.wall_only;
    memcpy(m, &e[i].v, sizeof e[i].v);
    index[i] = (double)i;
  }
  for (int i = 0; i < NKEY; i++) kf[i] = i;
  for (int i = 0; i < NVAL; i++) vf[i] = i;
  const size_t dk[2] = {n, NKEY}, dm[2] = {n, NVAL};
  const char *ak[] = {"/cache/index", "/cache/key_field"}, *am[] = {"/cache/index", "/cache/value_field"};
  if ((s = ewdls_db_writer_alloc(path, &w))) goto done;
  if ((s = ewdls_db_writer_set_provenance(w, program, version, commit, "{\"content\": \"mobility cache\"}")) ||
      (s = ewdls_db_writer_add_group(w, "/cache", "two-sphere-plus-wall mobility samples (ewdls_cache.h)")) ||
      (s = ewdls_db_writer_set_attr_string(w, "/cache", "solver", c->solver)) ||
      (s = ewdls_db_writer_put_axis(w, ak[0], n, index, "1", "entry number (entries sorted by key)")) ||
      (s = ewdls_db_writer_put_axis(w, ak[1], NKEY, kf, "1", "0 z1, 1 z2, 2 rho (units a), 3 multipole order, 4 embedded lower order (0: none), "
                                    "5 sphere-wall lubrication correction only (1) or both (0)")) ||
      (s = ewdls_db_writer_put_axis(w, am[1], NVAL, vf, "1", "0..8 dmu11 = mu11 - mu_s(z1), 9..17 mu12 at the order, 18..26 dmu11, 27..35 mu12 at the "
                                    "lower order (zero without one); row-major (x, y, z)")) ||
      (s = ewdls_db_writer_put(w, "/cache/key", 2, dk, ak, key, NULL, "a", "configuration and order of each sample")) ||
      (s = ewdls_db_writer_put(w, "/cache/mu", 2, dm, am, mu, NULL, "mu0", "dmu11 and mu12 of each sample at both orders")) ||
      (s = ewdls_db_writer_commit(w)))
    goto done;
done:
  ewdls_db_writer_free(w);
  free(e);
  free(key);
  free(mu);
  free(index);
  return s;
}

/* The writers' lock: an exclusive fcntl lock on path + ".lock", waited for.  The
 * descriptor (>= 0) releases it when closed; -1 and a status message on failure. */
static int lock_acquire(const char *path) {
  const size_t len = strlen(path);
  char *lp = malloc(len + 6);
  if (!lp) {
    ewdls_status_set(EWDLS_ENOMEM, "out of memory");
    return -1;
  }
  memcpy(lp, path, len);
  memcpy(lp + len, ".lock", 6);
  int fd = open(lp, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    ewdls_status_set(EWDLS_EIO, "cannot create the lock file '%s': %s", lp, strerror(errno));
    free(lp);
    return -1;
  }
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  int r;
  while ((r = fcntl(fd, F_SETLKW, &fl)) != 0 && errno == EINTR) {
  }
  if (r != 0) {
    ewdls_status_set(EWDLS_EIO, "cannot lock '%s': %s", lp, strerror(errno));
    close(fd);
    fd = -1;
  }
  free(lp);
  return fd;
}

int ewdls_cache_save(const ewdls_cache *c, const char *path, const char *program, const char *version,
                     const char *commit) {
  if (!c || !path) return ewdls_status_set(EWDLS_EINVAL, "ewdls_cache_save: NULL argument");
  if (c->n == 0) return EWDLS_SUCCESS;
  const int lock = lock_acquire(path);
  if (lock < 0) return EWDLS_EIO;
  const int s = write_file(c, path, program, version, commit);
  close(lock);
  return s;
}

int ewdls_cache_update(ewdls_cache *c, const char *path, const char *program, const char *version,
                       const char *commit) {
  if (!c || !path) return ewdls_status_set(EWDLS_EINVAL, "ewdls_cache_update: NULL argument");
  const int lock = lock_acquire(path);
  if (lock < 0) return EWDLS_EIO;
  int s = EWDLS_SUCCESS;
  file_id id;
  if (file_id_get(path, &id) && sync_unchanged(c, path, &id)) {
    /* the file is the one c last wrote or loaded, untouched since (under the lock no
     * writer can replace it now): c holds all of it, nothing to read back; and if c
     * gained nothing since it held exactly the file, the file is c already */
    if (c->n == c->sync_n) {
      close(lock);
      return EWDLS_SUCCESS;
    }
  } else if (access(path, F_OK) == 0) {
    /* A failed load leaves c holding only valid entries (each is inserted whole after
     * its checks), so the samples merged before the failure do no harm. */
    s = ewdls_cache_load(c, path);
    if (s == EWDLS_EINVAL) s = EWDLS_SUCCESS; /* another solver's file: stale, replaced */
  }
  if (!s && c->n && !(s = write_file(c, path, program, version, commit)) && file_id_get(path, &id))
    sync_set(c, path, &id, c->n); /* under the lock: the file just renamed into place */
  close(lock);
  return s;
}
