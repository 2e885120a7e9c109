/* test_db_fuzz.c: the reader path of ewdls-query on damaged copies of the SHIPPED
 * database (tables/ewdls.h5): the generic layer (test_db.c) on the real file plus
 * what a G query reads after opening it (/self -> the G2 interpolant).
 *
 * Cases: another schema_version (rewritten with the HDF5 API), no schema_version,
 * truncated copies, a flipped byte inside a data chunk the query reads, a file without
 * the group the query needs (/self deleted with H5Ldelete), and seeded single-byte
 * corruptions: half of them inside the chunks the query reads, a quarter in the first
 * 4 KiB (superblock, root group header and its attributes), a quarter anywhere.  Every case must end
 * with a clean status code (EFORMAT/EIO/EINVAL) or, when the byte was unused, with
 * exactly the pristine numbers (compared with ==: HDF5 stores doubles bit for bit).
 * Fuzz cases run in forked children (run_in_child, ewdls_test_files.h): a crash is a
 * failure, not the end of the test, and HDF5's leak on corrupted object headers
 * (HDFGroup/hdf5#6386) stays there.
 *
 * `test_db_fuzz --make DIR` only writes the damaged files into DIR (schema.h5,
 * noschema.h5, truncated.h5, chunk.h5, noself.h5, text.h5) for tests/cli/bad_db.sh.
 */
#define _POSIX_C_SOURCE 200809L

#include "ewdls_db.h"
#include "ewdls_g2.h"
#include "ewdls_status.h"
#include "ewdls_test.h"
#include "ewdls_test_files.h"

#include <stdint.h>
#include <string.h>

static const char SHIPPED[] = EWDLS_SOURCE_DIR "/tables/ewdls.h5";

/* The datasets a G query reads (query/query_common.c, query_load_g2_table). */
static const char *const SELF_PATHS[] = {"/self/gap", "/self/Delta_par", "/self/Delta_perp",
                                         "/self/Delta_par_err", "/self/Delta_perp_err"};
enum { NSELF = 5 };
/* Probe gaps (units of a): contact region, the middle of the table, its far end and
 * the analytic tail beyond it (ewdls_g2.h). */
static const double PROBE_EPS[] = {1e-5, 1e-2, 0.5, 3.0, 150.0, 1e3};
enum { NPROBE = 6 };

/* What `ewdls-query g` reads: open, the five /self datasets, the interpolant, and
 * Delta at the probe gaps into out[2 * NPROBE] (par, perp). */
static int query_read(const char *p, double out[2 * NPROBE]) {
  ewdls_db *db = NULL;
  int s = ewdls_db_open(p, &db);
  double *v[NSELF] = {0};
  size_t dims[EWDLS_DB_MAX_RANK], n = 0;
  int rank = 0;
  for (int i = 0; i < NSELF && !s; i++) {
    s = ewdls_db_read(db, SELF_PATHS[i], &v[i], dims, &rank);
    if (!s && (rank != 1 || (i && dims[0] != n))) s = EWDLS_EFORMAT;
    if (i == 0) n = dims[0];
  }
  ewdls_g2_table *t = NULL;
  if (!s && !(t = ewdls_g2_table_alloc(n, v[0], v[1], v[2], v[3], v[4]))) s = EWDLS_EFORMAT;
  for (int k = 0; k < NPROBE && !s; k++) s = ewdls_g2_delta(t, PROBE_EPS[k], &out[2 * k], &out[2 * k + 1]);
  ewdls_g2_table_free(t);
  for (int i = 0; i < NSELF; i++) free(v[i]);
  ewdls_db_close(db);
  return s;
}

/* The damaged copies used here and by tests/cli/bad_db.sh.  0 on success. */
static int make_bad_files(const char *dir, const unsigned char *buf, size_t n) {
  char p[512];
  int rc = 0;
#define PATH(name) (snprintf(p, sizeof p, "%s/%s", dir, name), p)
  rc |= write_bytes(PATH("schema.h5"), buf, n) || set_schema_version(p, EWDLS_DB_SCHEMA_VERSION + 1, 0);
  rc |= write_bytes(PATH("noschema.h5"), buf, n) || set_schema_version(p, 0, 1);
  rc |= write_bytes(PATH("truncated.h5"), buf, n / 2);
  rc |= write_bytes(PATH("noself.h5"), buf, n) || delete_link(p, "/self");
  rc |= write_bytes(PATH("text.h5"), (const unsigned char *)"not HDF5\n", 9);
  /* one byte flipped in the middle of the first chunk of /self/Delta_par: the
   * metadata is intact (open succeeds), Fletcher-32 must reject the read */
  haddr_t addr = 0;
  hsize_t size = 0;
  unsigned char *copy = malloc(n);
  if (!copy || chunks_of(SHIPPED, "/self/Delta_par", &addr, &size, 1) != 1 || addr + size > n) {
    free(copy);
    return -1;
  }
  memcpy(copy, buf, n);
  copy[addr + size / 2] ^= 0x5a;
  rc |= write_bytes(PATH("chunk.h5"), copy, n);
  free(copy);
#undef PATH
  return rc;
}

static void test_bad_files(const char *dir) {
  static const struct {
    const char *file;
    int want;          /* status of query_read */
    const char *words; /* in the message */
  } cases[] = {
      {"schema.h5", EWDLS_EFORMAT, "schema version"}, {"noschema.h5", EWDLS_EFORMAT, "schema_version"},
      {"truncated.h5", EWDLS_EFORMAT, "truncated.h5"}, {"noself.h5", EWDLS_EINVAL, "/self/gap"},
      {"text.h5", EWDLS_EFORMAT, "text.h5"},           {"chunk.h5", EWDLS_EFORMAT, "checksum"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    char p[512];
    double out[2 * NPROBE];
    snprintf(p, sizeof p, "%s/%s", dir, cases[i].file);
    int s = query_read(p, out);
    EWDLS_CHECK(s == cases[i].want, "%s: status %d, want %d (%s)", cases[i].file, s, cases[i].want,
                ewdls_status_message());
    EWDLS_CHECK(strstr(ewdls_status_message(), cases[i].words) != NULL, "%s: message '%s' lacks '%s'",
                cases[i].file, ewdls_status_message(), cases[i].words);
    EWDLS_CHECK(strchr(ewdls_status_message(), '\n') == NULL, "%s: one-line message", cases[i].file);
  }
  /* the chunk flip damages /self/Delta_par only: the rest of the file still reads */
  char p[512];
  snprintf(p, sizeof p, "%s/chunk.h5", dir);
  ewdls_db *db = NULL;
  double *d = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank;
  EWDLS_CHECK(ewdls_db_open(p, &db) == 0 && ewdls_db_read(db, "/self/Delta_perp", &d, dims, &rank) == 0,
              "chunk.h5: undamaged datasets read: %s", ewdls_status_message());
  free(d);
  ewdls_db_close(db);
  /* a truncated copy at many lengths: always EFORMAT, never data */
  unsigned char *buf = NULL;
  size_t n = 0;
  if (read_bytes(SHIPPED, &buf, &n) == 0) {
    const size_t cuts[] = {n - 1, n - 4096, 3 * n / 4, n / 10, 4096, 512, 8};
    snprintf(p, sizeof p, "%s/cut.h5", dir);
    for (size_t i = 0; i < sizeof cuts / sizeof *cuts; i++) {
      double out[2 * NPROBE];
      write_bytes(p, buf, cuts[i]);
      int s = query_read(p, out);
      EWDLS_CHECK(s == EWDLS_EFORMAT, "truncated to %zu of %zu bytes: status %d", cuts[i], n, s);
    }
    unlink(p);
  }
  free(buf);
}

/* One fuzz case (run in a child by run_in_child): status * 2 + (numbers == pristine). */
typedef struct {
  const char *path;
  const double *pristine;
} fuzz_arg;

static int fuzz_read(void *arg) {
  const fuzz_arg *f = arg;
  double out[2 * NPROBE];
  int s = query_read(f->path, out);
  int same = !s && memcmp(out, f->pristine, sizeof out) == 0;
  return (s & 63) * 2 + same;
}

static void test_fuzz(const char *dir, const double pristine[2 * NPROBE]) {
  unsigned char *buf = NULL;
  size_t n = 0;
  if (read_bytes(SHIPPED, &buf, &n) != 0) {
    EWDLS_CHECK(0, "read %s", SHIPPED);
    return;
  }
  /* the byte ranges the query reads: every chunk of the five /self datasets */
  enum { MAXCH = 64, METADATA_HEAD = 4096 };
  haddr_t addr[MAXCH];
  hsize_t size[MAXCH];
  int nch = 0;
  for (int i = 0; i < NSELF; i++) nch += chunks_of(SHIPPED, SELF_PATHS[i], addr + nch, size + nch, MAXCH - nch);
  EWDLS_CHECK(nch >= NSELF, "chunks of /self found: %d", nch);
  char q[512];
  snprintf(q, sizeof q, "%s/fuzz.h5", dir);
  uint64_t state = 0x2545f4914f6cdd1du; /* xorshift64*, fixed seed: deterministic */
  int iterations = 200, detected = 0, intact = 0, wrong = 0, crashed = 0, odd = 0;
  const char *env = getenv("EWDLS_DB_FUZZ"); /* EWDLS_DB_FUZZ=N: N cases (longer runs by hand) */
  if (env && atoi(env) > 0) iterations = atoi(env);
  for (int k = 0; k < iterations && nch > 0; k++) {
    state ^= state >> 12, state ^= state << 25, state ^= state >> 27;
    const uint64_t r = state * 0x2545f4914f6cdd1du;
    size_t off = (size_t)(r % n);
    if (k % 2) { /* odd cases: inside a chunk the query reads */
      const int c = (int)((r >> 20) % (uint64_t)nch);
      off = (size_t)(addr[c] + (r >> 40) % size[c]);
    } else if (k % 4 == 2) { /* every fourth: the superblock and root object header */
      off = (size_t)((r >> 20) % (n < METADATA_HEAD ? n : METADATA_HEAD));
    }
    const unsigned char flip = (unsigned char)(1 + (r >> 32) % 255);
    buf[off] ^= flip;
    write_bytes(q, buf, n);
    buf[off] ^= flip;
    fuzz_arg arg = {q, pristine};
    const int code = run_in_child(fuzz_read, &arg);
    const int s = code / 2;
    if (code < 0) {
      crashed++;
      EWDLS_CHECK(0, "fuzz %d: byte %zu ^ 0x%02x: reader crashed (code %d)", k, off, flip, code);
    } else if (s == EWDLS_SUCCESS) {
      if (code % 2) intact++;
      else {
        wrong++;
        EWDLS_CHECK(0, "fuzz %d: byte %zu ^ 0x%02x: wrong numbers without an error", k, off, flip);
      }
    } else if (s == EWDLS_EFORMAT || s == EWDLS_EIO || s == EWDLS_EINVAL) {
      detected++;
    } else {
      odd++;
      EWDLS_CHECK(0, "fuzz %d: byte %zu ^ 0x%02x: unexpected status %d", k, off, flip, s);
    }
  }
  /* every byte of a /self chunk is covered by its Fletcher-32 checksum */
  EWDLS_CHECK(detected >= iterations / 2, "fuzz: only %d of %d detected", detected, iterations);
  if (getenv("EWDLS_TEST_VERBOSE"))
    fprintf(stderr, "fuzz: %zu bytes, %d detected, %d harmless, %d wrong, %d crashed, %d odd\n", n, detected,
            intact, wrong, crashed, odd);
  unlink(q);
  free(buf);
}

int main(int argc, char **argv) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* the raw-HDF5 helpers must not print */
  unsigned char *buf = NULL;
  size_t n = 0;
  if (read_bytes(SHIPPED, &buf, &n) != 0) {
    fprintf(stderr, "cannot read %s\n", SHIPPED);
    return EXIT_FAILURE;
  }
  if (argc == 3 && strcmp(argv[1], "--make") == 0) {
    const int rc = make_bad_files(argv[2], buf, n);
    free(buf);
    if (rc) fprintf(stderr, "test_db_fuzz --make %s failed\n", argv[2]);
    return rc ? EXIT_FAILURE : EXIT_SUCCESS;
  }
  char dir[64];
  snprintf(dir, sizeof dir, "/tmp/ewdls_test_db_fuzz.XXXXXX");
  if (!mkdtemp(dir)) {
    free(buf);
    fprintf(stderr, "mkdtemp failed\n");
    return EXIT_FAILURE;
  }
  double pristine[2 * NPROBE];
  EWDLS_CHECK(query_read(SHIPPED, pristine) == 0, "the shipped database reads: %s", ewdls_status_message());
  EWDLS_CHECK(make_bad_files(dir, buf, n) == 0, "damaged copies written");
  free(buf);
  test_bad_files(dir);
  test_fuzz(dir, pristine);
  static const char *const made[] = {"schema.h5", "noschema.h5", "truncated.h5", "noself.h5", "text.h5", "chunk.h5"};
  for (size_t i = 0; i < sizeof made / sizeof *made; i++) {
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, made[i]);
    unlink(p);
  }
  EWDLS_CHECK(rmdir(dir) == 0, "temporary directory %s not empty", dir);
  return ewdls_test_finish();
}
