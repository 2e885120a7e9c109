/* test_faults.c: nothing is lost when a write fails at the system-call level.
 *
 * The file-size limit (setrlimit RLIMIT_FSIZE, what `ulimit -f` sets) makes write(2)
 * fail with EFBIG once the file would grow past the limit: a real failing write in
 * the kernel, below the database layer, as a full disk gives ENOSPC.  Each case runs
 * in a forked child (the limit is per process) that replaces a good previous file:
 *
 *   - a database (ewdls_db_writer: in-memory HDF5 image written at commit),
 *   - a mobility-sample cache (ewdls_cache_update, under its lock),
 *   - a picture (ewdls_plot_write, SVG and PNG),
 *
 * with the limit at 0, 1, 512 bytes, one page, 2 pages, size - 1 and size bytes (size:
 * the length of the file that would be written, measured without a limit first).
 * Below the size the call must fail with EWDLS_EIO and a one-line message naming
 * "File too large", the child must not be killed by SIGXFSZ, the previous file must
 * be byte-identical and no temporary file may remain; at the size it must succeed and
 * the new file read back must hold exactly the values put.  tests/cli/faults.sh
 * adds full disks (tmpfs), kill -9 and concurrent programs.
 */
#define _XOPEN_SOURCE 700 /* mkdtemp, setrlimit, fork */

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ewdls_cache.h"
#include "ewdls_db.h"
#include "ewdls_plot.h"
#include "ewdls_test.h"

/* fontconfig keeps its cache for the life of the process (see test_plot.c). */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

static char dir[256];

/* Number of values of the test database: 3 data sets of 4000 doubles (96 KB of values,
 * so the file spans many pages and the limit falls inside the data). */
#define NV 4000

static void values(double *x, double *v, double *e, double seed) {
  for (int i = 0; i < NV; i++) {
    x[i] = i;
    v[i] = sin(seed + 0.001 * i) + 2.0; /* never 0: a zero-filled file would show */
    e[i] = 1e-9 * (1 + i % 7);
  }
}

static int write_db(const char *path, double seed) {
  static double x[NV], v[NV], e[NV];
  values(x, v, e, seed);
  const size_t n = NV;
  const char *axes[] = {"/t/x"};
  ewdls_db_writer *w = NULL;
  int s = ewdls_db_writer_alloc(path, &w);
  if (!s) s = ewdls_db_writer_set_provenance(w, "test_faults", "0", "none", "{}");
  if (!s) s = ewdls_db_writer_put_axis(w, "/t/x", n, x, "1", "index");
  if (!s) s = ewdls_db_writer_put(w, "/t/v", 1, &n, axes, v, e, "1", "values");
  if (!s) s = ewdls_db_writer_commit(w);
  ewdls_db_writer_free(w);
  return s;
}

/* 1 if path holds the database write_db(path, seed) writes. */
static int db_holds(const char *path, double seed) {
  static double x[NV], v[NV], e[NV];
  values(x, v, e, seed);
  ewdls_db *db = NULL;
  double *rv = NULL, *re = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank, ok = ewdls_db_open(path, &db) == EWDLS_SUCCESS && ewdls_db_read(db, "/t/v", &rv, dims, &rank) == 0 &&
                 ewdls_db_read_err(db, "/t/v", &re, dims, &rank) == 0 && dims[0] == NV &&
                 memcmp(rv, v, sizeof v) == 0 && memcmp(re, e, sizeof e) == 0;
  free(rv), free(re);
  ewdls_db_close(db);
  return ok;
}

#define NCACHE 300
static void cache_entry(int i, ewdls_cache_key *k, ewdls_cache_value *v) {
  k->z1 = 1.0 + 1.0 / (i + 2.0), k->z2 = 2.5 + i / 13.0, k->rho = 2.0 + i / 17.0, k->order = 6;
  k->order_low = 4, k->wall_only = 0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      v->dmu11[a][b] = 1.0 / (1 + i + a + b), v->mu12[a][b] = -1.0 / (2 + i + a * b);
      v->dmu11_low[a][b] = 1.0 / (3 + i + a + b), v->mu12_low[a][b] = -1.0 / (4 + i + a * b);
    }
}

/* Entries [lo, hi) merged into the cache file (ewdls_cache_update). */
static int write_cache(const char *path, int lo, int hi) {
  ewdls_cache *c;
  ewdls_cache_key k;
  ewdls_cache_value v;
  if (ewdls_cache_alloc("solver-t", &c)) return EWDLS_ENOMEM;
  for (int i = lo; i < hi; i++) cache_entry(i, &k, &v), ewdls_cache_insert(c, &k, &v);
  int s = ewdls_cache_update(c, path, "test_faults", "0", "none");
  ewdls_cache_free(c);
  return s;
}

static int cache_count(const char *path) {
  ewdls_cache *c;
  if (ewdls_cache_alloc("solver-t", &c)) return -1;
  int n = ewdls_cache_load(c, path) == EWDLS_SUCCESS ? (int)ewdls_cache_size(c) : -1;
  ewdls_cache_free(c);
  return n;
}

#define NPLOT 2000
static int write_plot(const char *path, double seed) {
  static double x[NPLOT], y[NPLOT];
  for (int i = 0; i < NPLOT; i++) x[i] = i, y[i] = sin(seed + 0.01 * i);
  ewdls_plot_series se = {"series", NPLOT, x, y, EWDLS_PLOT_LINE};
  ewdls_plot_spec sp = {.title = "t", .xlabel = "x", .ylabel = "y", .nseries = 1, .series = &se};
  return ewdls_plot_write(path, &sp);
}

static char *slurp(const char *path, long *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *n = ftell(f);
  rewind(f);
  char *b = malloc((size_t)*n + 1);
  if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) free(b), b = NULL;
  fclose(f);
  return b;
}

static int temp_files(void) {
  DIR *d = opendir(dir);
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));)
    if (strstr(e->d_name, ".tmp.")) n++;
  if (d) closedir(d);
  return n;
}

/* What a child reports through its exit status. */
enum { CHILD_OK = 0, CHILD_FAILED_EFBIG = 1, CHILD_FAILED_OTHER = 2 };

typedef int (*writer_fn)(const char *path, int variant);
static int db_new(const char *p, int v) { return write_db(p, 1.0 + v); }
static int cache_new(const char *p, int v) { return write_cache(p, 100 + v, NCACHE); }
static int plot_new(const char *p, int v) { return write_plot(p, 2.0 + v); }

/* Run fn(path) in a child with the file-size limit `limit` (RLIM_INFINITY: none). */
static int run_limited(writer_fn fn, const char *path, rlim_t limit, int *killed_by) {
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    struct rlimit rl = {limit, limit};
    if (limit != RLIM_INFINITY && setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(3);
    int s = fn(path, 0);
    if (s == EWDLS_SUCCESS) _exit(CHILD_OK);
    const char *m = ewdls_status_message();
    int one_line = strchr(m, '\n') == NULL;
    _exit(s == EWDLS_EIO && one_line && strstr(m, "File too large") ? CHILD_FAILED_EFBIG : CHILD_FAILED_OTHER);
  }
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid) return -1;
  *killed_by = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The suite for one kind of file: `prev` already holds a good previous file. */
static void suite(const char *what, writer_fn fn, const char *path, const char *ext_probe) {
  long nprev = 0, nnew = 0;
  char *prev = slurp(path, &nprev);
  EWDLS_CHECK(prev != NULL && nprev > 0, "%s: previous file", what);
  /* the size of the new file, written once without a limit over a copy of the
   * previous one (a cache update merges with what is there) */
  FILE *cp = fopen(ext_probe, "wb");
  EWDLS_CHECK(cp && fwrite(prev, 1, (size_t)nprev, cp) == (size_t)nprev && fclose(cp) == 0, "%s: probe copy", what);
  int sig = 0;
  EWDLS_CHECK(run_limited(fn, ext_probe, RLIM_INFINITY, &sig) == CHILD_OK, "%s: unlimited write", what);
  free(slurp(ext_probe, &nnew));
  remove(ext_probe);
  EWDLS_CHECK(nnew > 8192, "%s: the new file spans several pages (%ld bytes)", what, nnew);
  const rlim_t limits[] = {0, 1, 512, 4096, 8192, (rlim_t)nnew - 1};
  for (size_t i = 0; i < sizeof limits / sizeof *limits; i++) {
    int rc = run_limited(fn, path, limits[i], &sig);
    EWDLS_CHECK(rc == CHILD_FAILED_EFBIG && sig == 0,
                "%s, limit %lu bytes: exit %d, signal %d (want a one-line EIO naming File too large, no SIGXFSZ)",
                what, (unsigned long)limits[i], rc, sig);
    long n = 0;
    char *now = slurp(path, &n);
    EWDLS_CHECK(now && n == nprev && memcmp(now, prev, (size_t)n) == 0,
                "%s, limit %lu bytes: previous file not byte-identical", what, (unsigned long)limits[i]);
    free(now);
    EWDLS_CHECK(temp_files() == 0, "%s, limit %lu bytes: temporary file left", what, (unsigned long)limits[i]);
  }
  EWDLS_CHECK(run_limited(fn, path, (rlim_t)nnew, &sig) == CHILD_OK, "%s: limit = size succeeds", what);
  free(prev);
}

int main(void) {
  ewdls_status_init();
  snprintf(dir, sizeof dir, "/tmp/ewdls_faults_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  char p[320], probe[320];

  snprintf(p, sizeof p, "%s/db.h5", dir);
  snprintf(probe, sizeof probe, "%s/probe.h5", dir);
  EWDLS_CHECK(write_db(p, 0.0) == EWDLS_SUCCESS, "previous database: %s", ewdls_status_message());
  suite("database", db_new, p, probe);
  EWDLS_CHECK(db_holds(p, 1.0), "database written at limit = size holds exactly the values put");

  snprintf(p, sizeof p, "%s/cache.h5", dir);
  EWDLS_CHECK(write_cache(p, 0, 100) == EWDLS_SUCCESS, "previous cache: %s", ewdls_status_message());
  suite("cache", cache_new, p, probe);
  EWDLS_CHECK(cache_count(p) == NCACHE, "cache written at the limit holds the union: %d of %d", cache_count(p),
              NCACHE);

  const char *ext[2] = {"svg", "png"};
  for (int f = 0; f < 2; f++) {
    snprintf(p, sizeof p, "%s/pic.%s", dir, ext[f]);
    snprintf(probe, sizeof probe, "%s/probe.%s", dir, ext[f]);
    EWDLS_CHECK(write_plot(p, 0.0) == EWDLS_SUCCESS, "previous %s: %s", ext[f], ewdls_status_message());
    suite(ext[f], plot_new, p, probe);
  }

  /* non-regular targets are refused before any work: a FIFO would block a reader
   * forever, a directory fail only at the rename */
  snprintf(p, sizeof p, "%s/fifo", dir);
  EWDLS_CHECK(mkfifo(p, 0600) == 0, "mkfifo");
  ewdls_db *db = NULL;
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EIO && strstr(ewdls_status_message(), "not a regular file"),
              "a FIFO is refused as a database: %s", ewdls_status_message());
  ewdls_db_writer *w = NULL;
  EWDLS_CHECK(ewdls_db_writer_alloc(p, &w) == EWDLS_EINVAL && w == NULL, "a FIFO is refused as a database to write");
  EWDLS_CHECK(ewdls_db_writer_alloc(dir, &w) == EWDLS_EINVAL && strstr(ewdls_status_message(), "directory"),
              "a directory is refused as a database to write: %s", ewdls_status_message());
  remove(p);

  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "note: could not remove %s\n", dir);
  return ewdls_test_finish();
}
