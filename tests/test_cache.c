/* test_cache.c: the mobility-sample cache (src/cache/ewdls_cache.h): bitwise round
 * trip through the file, file content independent of insertion order (what makes
 * shard merges exact), conflicts and foreign solvers refused, lookups of absent keys;
 * concurrent writers (forked processes updating one file) lose no sample, readers do
 * not wait for a writer's lock; non-finite keys and values refused. */
#define _XOPEN_SOURCE 700 /* mkdtemp, nextafter, fork */
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ewdls_cache.h"
#include "ewdls_db.h"
#include "ewdls_test.h"

#define N 500

/* An empty cache for `id`, its allocation checked (NULL on failure). */
static ewdls_cache *cache_new(const char *id) {
  ewdls_cache *c;
  EWDLS_CHECK(ewdls_cache_alloc(id, &c) == EWDLS_SUCCESS, "cache alloc: %s", ewdls_status_message());
  return c;
}

static void entry(int i, ewdls_cache_key *k, ewdls_cache_value *v) {
  /* keys with full-precision doubles (as quadrature nodes are), values distinct per key */
  k->z1 = 1.0 + 1.0 / (i + 3.0);
  k->z2 = k->z1 + i / 7.0;
  k->rho = 2.0 + i / 11.0;
  k->order = 4 + i % 3;
  k->order_low = i % 4; /* 0 (none) .. 3, below every order */
  k->wall_only = (i / 4) % 2;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      v->dmu11[a][b] = 1.0 / (1.0 + i + 3 * a + b);
      v->mu12[a][b] = -1.0 / (2.0 + i * 1.5 + 3 * a + b);
      v->dmu11_low[a][b] = k->order_low ? 1.0 / (1.5 + i + 3 * a + b) : 0.0;
      v->mu12_low[a][b] = k->order_low ? -1.0 / (2.5 + i * 1.5 + 3 * a + b) : 0.0;
    }
}

/* Writers: each child updates the file `path` ROUNDS times with its own entries i of
 * residue `r` mod NWRITERS, inserting a few more before each update.  Exit status 0 if
 * every update succeeded. */
#define NWRITERS 3
#define ROUNDS 6
static int writer_child(const char *path, int r) {
  ewdls_cache *c = cache_new("solver-x");
  ewdls_cache_key k;
  ewdls_cache_value v;
  int bad = !c;
  for (int round = 0; round < ROUNDS && !bad; round++) {
    for (int i = r + NWRITERS * round; i < N; i += NWRITERS * ROUNDS) {
      entry(i, &k, &v);
      bad |= ewdls_cache_insert(c, &k, &v) != EWDLS_SUCCESS;
    }
    bad |= ewdls_cache_update(c, path, "test", "0", "none") != EWDLS_SUCCESS;
  }
  ewdls_cache_free(c);
  return bad;
}

/* A cache file holding one entry whose key or value has a NaN (written through the
 * database layer, as a corrupted or hand-made file would be). */
static int write_nan_cache(const char *path, int nan_in_key) {
  double key[6] = {1.5, 2.5, 3.0, 4, 3, 0}, mu[36] = {0}, index[1] = {0}, kf[6] = {0, 1, 2, 3, 4, 5}, vf[36];
  for (int i = 0; i < 36; i++) vf[i] = i, mu[i] = 0.1 * (i + 1);
  if (nan_in_key) key[1] = NAN;
  else mu[4] = NAN;
  const size_t dk[2] = {1, 6}, dm[2] = {1, 36};
  const char *ak[] = {"/cache/index", "/cache/key_field"}, *am[] = {"/cache/index", "/cache/value_field"};
  ewdls_db_writer *w = NULL;
  int s = ewdls_db_writer_alloc(path, &w);
  if (!s) s = ewdls_db_writer_set_provenance(w, "test", "0", "none", "");
  if (!s) s = ewdls_db_writer_add_group(w, "/cache", "test");
  if (!s) s = ewdls_db_writer_set_attr_string(w, "/cache", "solver", "solver-x");
  if (!s) s = ewdls_db_writer_put_axis(w, ak[0], 1, index, "1", "entry");
  if (!s) s = ewdls_db_writer_put_axis(w, ak[1], 6, kf, "1", "key field");
  if (!s) s = ewdls_db_writer_put_axis(w, am[1], 36, vf, "1", "value field");
  if (!s) s = ewdls_db_writer_put(w, "/cache/key", 2, dk, ak, key, NULL, "a", "keys");
  if (!s) s = ewdls_db_writer_put(w, "/cache/mu", 2, dm, am, mu, NULL, "mu0", "values");
  if (!s) s = ewdls_db_writer_commit(w);
  ewdls_db_writer_free(w);
  return s;
}

static int file_bytes(const char *path, const char *ds, char *out, size_t n) {
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "h5dump -d %s -b LE -o %s.bin %s >/dev/null 2>&1", ds, path, path);
  if (system(cmd) != 0) return -1;
  snprintf(cmd, sizeof cmd, "%s.bin", path);
  FILE *f = fopen(cmd, "rb");
  if (!f) return -1;
  size_t m = fread(out, 1, n, f);
  fclose(f);
  remove(cmd);
  return (int)m;
}

int main(void) {
  ewdls_status_init();
  char dir[] = "/tmp/ewdls_test_cache_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char pa[256], pb[256], pc[256];
  snprintf(pa, sizeof pa, "%s/a.h5", dir);
  snprintf(pb, sizeof pb, "%s/b.h5", dir);
  snprintf(pc, sizeof pc, "%s/c.h5", dir);
  /* a failed constructor leaves NULL in its out-pointer and says why */
  ewdls_cache *keep = cache_new("solver-x"), *none = keep;
  EWDLS_CHECK(ewdls_cache_alloc(NULL, &none) == EWDLS_EINVAL && !none && strstr(ewdls_status_message(), "NULL solver id"),
              "NULL solver id: *c = NULL, message '%s'", ewdls_status_message());
  ewdls_cache_free(keep);

  ewdls_cache *a = cache_new("solver-x"), *b = cache_new("solver-x");
  ewdls_cache_key k;
  ewdls_cache_value v, w;
  for (int i = 0; i < N; i++) { /* a: forward order, b: a permutation */
    entry(i, &k, &v);
    EWDLS_CHECK(ewdls_cache_insert(a, &k, &v) == EWDLS_SUCCESS, "insert %d", i);
    entry((i * 7) % N, &k, &v); /* 7 is coprime with N = 500 */
    EWDLS_CHECK(ewdls_cache_insert(b, &k, &v) == EWDLS_SUCCESS, "insert permuted %d", i);
  }
  EWDLS_CHECK(ewdls_cache_size(a) == N && ewdls_cache_size(b) == N, "sizes %zu %zu", ewdls_cache_size(a),
              ewdls_cache_size(b));
  /* equal re-insert is a no-op; a different value for the same key a conflict */
  entry(17, &k, &v);
  EWDLS_CHECK(ewdls_cache_insert(a, &k, &v) == EWDLS_SUCCESS && ewdls_cache_size(a) == N, "equal re-insert");
  w = v;
  w.mu12[1][2] = nextafter(w.mu12[1][2], 1.0); /* one ulp */
  EWDLS_CHECK(ewdls_cache_insert(a, &k, &w) == EWDLS_EFAILED, "a one-ulp conflict is detected");
  EWDLS_CHECK(strstr(ewdls_status_message(), "conflict") != NULL, "conflict message: %s", ewdls_status_message());
  /* absent keys: same configuration at another order, one ulp off in rho */
  k.order += 10;
  EWDLS_CHECK(!ewdls_cache_lookup(a, &k, NULL), "other order is absent");
  k.order -= 10;
  /* the embedded lower order and the lubrication mode are part of the key */
  k.order_low = (k.order_low + 1) % 4;
  EWDLS_CHECK(!ewdls_cache_lookup(a, &k, NULL), "other embedded order is absent");
  k.order_low = (k.order_low + 3) % 4;
  k.wall_only = !k.wall_only;
  EWDLS_CHECK(!ewdls_cache_lookup(a, &k, NULL), "other lubrication mode is absent");
  k.wall_only = !k.wall_only;
  EWDLS_CHECK(ewdls_cache_lookup(a, &k, NULL), "the key itself is present");
  {
    ewdls_cache_key bad = k;
    bad.order_low = bad.order;
    EWDLS_CHECK(ewdls_cache_insert(a, &bad, &v) == EWDLS_EINVAL, "embedded order = order refused");
    bad = k;
    bad.wall_only = 2;
    EWDLS_CHECK(ewdls_cache_insert(a, &bad, &v) == EWDLS_EINVAL, "wall_only 2 refused");
  }
  k.rho = nextafter(k.rho, 10.0);
  EWDLS_CHECK(!ewdls_cache_lookup(a, &k, NULL), "one ulp off is absent");

  EWDLS_CHECK(ewdls_cache_save(a, pa, "test", "0", "none") == EWDLS_SUCCESS, "save a: %s", ewdls_status_message());
  EWDLS_CHECK(ewdls_cache_save(b, pb, "test", "0", "none") == EWDLS_SUCCESS, "save b");
  static char ba[N * 18 * 8 + 16], bb[N * 18 * 8 + 16];
  for (int d = 0; d < 2; d++) {
    const char *ds = d ? "/cache/mu" : "/cache/key";
    int na = file_bytes(pa, ds, ba, sizeof ba), nb = file_bytes(pb, ds, bb, sizeof bb);
    EWDLS_CHECK(na > 0 && na == nb && memcmp(ba, bb, (size_t)na) == 0, "%s independent of insertion order", ds);
  }
  /* round trip: every value back bitwise */
  ewdls_cache *c = cache_new("solver-x");
  EWDLS_CHECK(ewdls_cache_load(c, pa) == EWDLS_SUCCESS && ewdls_cache_size(c) == N, "load: %s",
              ewdls_status_message());
  int bad = 0;
  for (int i = 0; i < N; i++) {
    entry(i, &k, &v);
    if (!ewdls_cache_lookup(c, &k, &w) || memcmp(&v, &w, sizeof v) != 0) bad++;
  }
  EWDLS_CHECK(bad == 0, "%d entries differ after the round trip", bad);
  /* loading the same file twice merges to the same set */
  EWDLS_CHECK(ewdls_cache_load(c, pb) == EWDLS_SUCCESS && ewdls_cache_size(c) == N, "idempotent merge");
  /* a foreign solver is refused, naming both */
  ewdls_cache *f = cache_new("solver-y");
  EWDLS_CHECK(ewdls_cache_load(f, pa) == EWDLS_EINVAL && strstr(ewdls_status_message(), "solver-x") &&
                  strstr(ewdls_status_message(), "solver-y"),
              "foreign solver: %s", ewdls_status_message());
  /* a conflicting file is refused on merge */
  ewdls_cache *g = cache_new("solver-x");
  entry(3, &k, &v);
  v.dmu11[0][0] += 1e-3;
  ewdls_cache_insert(g, &k, &v);
  ewdls_cache_save(g, pc, "test", "0", "none");
  EWDLS_CHECK(ewdls_cache_load(c, pc) == EWDLS_EFAILED, "merge of a conflicting cache refused");
  EWDLS_CHECK(ewdls_cache_load(c, "/nonexistent/x.h5") == EWDLS_EIO, "missing file: EIO");

  /* NaN keys and values: refused on insert and in a file */
  entry(5, &k, &v);
  k.z2 = NAN;
  EWDLS_CHECK(ewdls_cache_insert(g, &k, &v) == EWDLS_EINVAL, "NaN key refused on insert");
  entry(5, &k, &v);
  v.mu12[2][2] = INFINITY;
  EWDLS_CHECK(ewdls_cache_insert(g, &k, &v) == EWDLS_EINVAL, "infinite value refused on insert");
  for (int nk = 0; nk < 2; nk++) {
    ewdls_cache *h = cache_new("solver-x");
    EWDLS_CHECK(write_nan_cache(pc, nk) == EWDLS_SUCCESS, "write a NaN cache: %s", ewdls_status_message());
    EWDLS_CHECK(ewdls_cache_load(h, pc) == EWDLS_EFORMAT && ewdls_cache_size(h) == 0 &&
                    strstr(ewdls_status_message(), "non-finite"),
                "a cache file with a NaN %s is refused: %s", nk ? "key" : "value", ewdls_status_message());
    ewdls_cache_free(h);
  }

  /* update = merge with the file under the lock: two halves give the union, and the
   * updating cache gains the file's entries */
  char pd[256], pl[300];
  snprintf(pd, sizeof pd, "%s/d.h5", dir);
  snprintf(pl, sizeof pl, "%s.lock", pd);
  ewdls_cache *h1 = cache_new("solver-x"), *h2 = cache_new("solver-x");
  for (int i = 0; i < N; i++) {
    entry(i, &k, &v);
    ewdls_cache_insert(i < N / 2 ? h1 : h2, &k, &v);
  }
  EWDLS_CHECK(ewdls_cache_update(h1, pd, "test", "0", "none") == EWDLS_SUCCESS &&
                  ewdls_cache_update(h2, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(h2) == N,
              "update merges: %zu in the second writer", ewdls_cache_size(h2));
  ewdls_cache *h3 = cache_new("solver-x");
  EWDLS_CHECK(ewdls_cache_load(h3, pd) == EWDLS_SUCCESS && ewdls_cache_size(h3) == N, "file holds the union: %zu",
              ewdls_cache_size(h3));
  ewdls_cache_free(h1), ewdls_cache_free(h2), ewdls_cache_free(h3);
  /* an update of the file the cache itself wrote last, unchanged since, reads nothing
   * back and, with no new entry, writes nothing (the same inode and times); once another
   * writer has replaced the file, the update merges it again (no sample lost) */
  remove(pd);
  ewdls_cache *o1 = cache_new("solver-x"), *o2 = cache_new("solver-x"), *o3 = cache_new("solver-x");
  for (int i = 0; i < N; i++) {
    entry(i, &k, &v);
    ewdls_cache_insert(i < N / 3 ? o1 : i < 2 * N / 3 ? o2 : o3, &k, &v);
  }
  struct stat st0, st1;
  EWDLS_CHECK(ewdls_cache_update(o1, pd, "test", "0", "none") == EWDLS_SUCCESS && stat(pd, &st0) == 0 &&
                  ewdls_cache_update(o1, pd, "test", "0", "none") == EWDLS_SUCCESS && stat(pd, &st1) == 0 &&
                  st0.st_ino == st1.st_ino && st0.st_mtim.tv_nsec == st1.st_mtim.tv_nsec &&
                  st0.st_mtim.tv_sec == st1.st_mtim.tv_sec,
              "an update with nothing new leaves its own file as it is");
  EWDLS_CHECK(ewdls_cache_update(o2, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(o2) == 2 * N / 3,
              "a second writer merges the first's file: %zu", ewdls_cache_size(o2));
  /* o1's own file was replaced: with one new entry, its update must read o2's first */
  for (int i = 2 * N / 3; i < 2 * N / 3 + 1; i++) {
    entry(i, &k, &v);
    ewdls_cache_insert(o1, &k, &v);
  }
  EWDLS_CHECK(ewdls_cache_update(o1, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(o1) == 2 * N / 3 + 1,
              "an update after another writer's merges its samples: %zu", ewdls_cache_size(o1));
  /* o1 synced again: o3's entries arrive by o3's update; o1 adds nothing, o3 everything */
  EWDLS_CHECK(ewdls_cache_update(o3, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(o3) == N,
              "third writer: the union %zu", ewdls_cache_size(o3));
  ewdls_cache *o4 = cache_new("solver-x");
  EWDLS_CHECK(ewdls_cache_update(o1, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(o1) == N &&
                  ewdls_cache_load(o4, pd) == EWDLS_SUCCESS && ewdls_cache_size(o4) == N,
              "the file and the first writer hold all %d: %zu, %zu", N, ewdls_cache_size(o4), ewdls_cache_size(o1));
  /* a cache loaded from the file and updated with nothing new leaves it as it is */
  EWDLS_CHECK(stat(pd, &st0) == 0 && ewdls_cache_update(o4, pd, "test", "0", "none") == EWDLS_SUCCESS &&
                  stat(pd, &st1) == 0 && st0.st_ino == st1.st_ino && st0.st_mtim.tv_nsec == st1.st_mtim.tv_nsec &&
                  st0.st_mtim.tv_sec == st1.st_mtim.tv_sec,
              "an update after a load with nothing new leaves the file as it is");
  ewdls_cache_free(o1), ewdls_cache_free(o2), ewdls_cache_free(o3), ewdls_cache_free(o4);
  /* a file of another solver is stale: update replaces it */
  ewdls_cache *y = cache_new("solver-y");
  entry(1, &k, &v);
  ewdls_cache_insert(y, &k, &v);
  EWDLS_CHECK(ewdls_cache_update(y, pd, "test", "0", "none") == EWDLS_SUCCESS && ewdls_cache_size(y) == 1,
              "another solver's file is replaced, not merged");
  ewdls_cache_free(y);
  remove(pd);

  /* concurrent writers: NWRITERS processes, ROUNDS updates each, disjoint entries; the
   * file must end with all N (a plain save would keep only the last writer's) */
  pid_t kid[NWRITERS];
  for (int r = 0; r < NWRITERS; r++)
    if ((kid[r] = fork()) == 0) _exit(writer_child(pd, r));
  int kids_ok = 1;
  for (int r = 0; r < NWRITERS; r++) {
    int st = 0;
    kids_ok &= kid[r] > 0 && waitpid(kid[r], &st, 0) == kid[r] && WIFEXITED(st) && WEXITSTATUS(st) == 0;
  }
  EWDLS_CHECK(kids_ok, "every concurrent update succeeded");
  ewdls_cache *u = cache_new("solver-x");
  EWDLS_CHECK(ewdls_cache_load(u, pd) == EWDLS_SUCCESS && ewdls_cache_size(u) == N,
              "concurrent writers lost no sample: %zu of %d", ewdls_cache_size(u), N);
  bad = 0;
  for (int i = 0; i < N; i++) {
    entry(i, &k, &v);
    if (!ewdls_cache_lookup(u, &k, &w) || memcmp(&v, &w, sizeof v) != 0) bad++;
  }
  EWDLS_CHECK(bad == 0, "%d entries differ after concurrent updates", bad);
  ewdls_cache_free(u);

  /* readers never wait: with the writers' lock held by another process, a load still
   * succeeds at once (the child's alarm would kill it after 20 s) */
  int lfd = open(pl, O_RDWR | O_CREAT, 0666);
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  EWDLS_CHECK(lfd >= 0 && fcntl(lfd, F_SETLK, &fl) == 0, "take the writers' lock");
  pid_t rk = fork();
  if (rk == 0) {
    alarm(20);
    ewdls_cache *rc = cache_new("solver-x");
    _exit(ewdls_cache_load(rc, pd) == EWDLS_SUCCESS && ewdls_cache_size(rc) == N ? 0 : 1);
  }
  int st = 0;
  EWDLS_CHECK(rk > 0 && waitpid(rk, &st, 0) == rk && WIFEXITED(st) && WEXITSTATUS(st) == 0,
              "a reader does not wait for a writer's lock (status %d)", st);
  close(lfd);

  ewdls_cache_free(a), ewdls_cache_free(b), ewdls_cache_free(c), ewdls_cache_free(f), ewdls_cache_free(g);
  remove(pa), remove(pb), remove(pc), remove(pd), remove(pl);
  snprintf(pl, sizeof pl, "%s.lock", pa), remove(pl);
  snprintf(pl, sizeof pl, "%s.lock", pb), remove(pl);
  snprintf(pl, sizeof pl, "%s.lock", pc), remove(pl);
  rmdir(dir);
  return ewdls_test_finish();
}
