/* test_cache.c: the mobility-sample cache (src/cache/ewdls_cache.h): bitwise round
 * trip through the file, file content independent of insertion order (what makes
 * shard merges exact), conflicts and foreign solvers refused, lookups of absent keys. */
#define _XOPEN_SOURCE 700 /* mkdtemp, nextafter */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ewdls_cache.h"
#include "ewdls_test.h"

#define N 500

static void entry(int i, ewdls_cache_key *k, ewdls_cache_value *v) {
  /* keys with full-precision doubles (as quadrature nodes are), values distinct per key */
  k->z1 = 1.0 + 1.0 / (i + 3.0);
  k->z2 = k->z1 + i / 7.0;
  k->rho = 2.0 + i / 11.0;
  k->order = 4 + i % 3;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      v->mu11[a][b] = 1.0 / (1.0 + i + 3 * a + b);
      v->mu12[a][b] = -1.0 / (2.0 + i * 1.5 + 3 * a + b);
    }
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

  ewdls_cache *a = ewdls_cache_alloc("solver-x"), *b = ewdls_cache_alloc("solver-x");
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
  ewdls_cache *c = ewdls_cache_alloc("solver-x");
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
  ewdls_cache *f = ewdls_cache_alloc("solver-y");
  EWDLS_CHECK(ewdls_cache_load(f, pa) == EWDLS_EINVAL && strstr(ewdls_status_message(), "solver-x") &&
                  strstr(ewdls_status_message(), "solver-y"),
              "foreign solver: %s", ewdls_status_message());
  /* a conflicting file is refused on merge */
  ewdls_cache *g = ewdls_cache_alloc("solver-x");
  entry(3, &k, &v);
  v.mu11[0][0] += 1e-3;
  ewdls_cache_insert(g, &k, &v);
  ewdls_cache_save(g, pc, "test", "0", "none");
  EWDLS_CHECK(ewdls_cache_load(c, pc) == EWDLS_EFAILED, "merge of a conflicting cache refused");
  EWDLS_CHECK(ewdls_cache_load(c, "/nonexistent/x.h5") == EWDLS_EIO, "missing file: EIO");

  ewdls_cache_free(a), ewdls_cache_free(b), ewdls_cache_free(c), ewdls_cache_free(f), ewdls_cache_free(g);
  remove(pa), remove(pb), remove(pc), rmdir(dir);
  return ewdls_test_finish();
}
