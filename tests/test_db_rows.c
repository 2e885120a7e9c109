/* test_db_rows.c: rows read as stored chunks (src/db/db_rows.h, behind ewdls_db_read_rows).
 *
 * References (a second method for each claim):
 *   - db_fletcher32 against a transcription of HDF5's H5_checksum_fletcher32 one word per step
 *     (its algorithm as H5checksum.c states it): the same 32-bit value for every length 0..1500,
 *     odd lengths included, random bytes and all bytes 0xFF (the largest sums, folds at every
 *     block), and for the /h2 chunk size;
 *   - the direct path against H5Dread: a data set in the /h2 values layout (one chunk per row,
 *     Fletcher-32 alone) read by ewdls_db_read_rows equals the doubles written, bit for bit,
 *     and db_rows_direct accepts it; a shuffled + deflated data set is not taken (0) and still
 *     read right through H5Dread; the shipped database's /h2/S2_dist rows equal ewdls_db_read's
 *     whole read (H5Dread) bit for bit;
 *   - damage: one byte of a chunk changed: db_rows_direct declines (0) and ewdls_db_read_rows
 *     reports the checksum failure (EWDLS_EFORMAT) as HDF5's filter always did.
 * Every comparison is exact: the claim is identity.
 */
#define _POSIX_C_SOURCE 200809L
#include "db_rows.h"
#include "ewdls_db.h"
#include "ewdls_status.h"
#include "ewdls_test.h"
#include "ewdls_test_files.h"

#include <stdint.h>
#include <string.h>

/* HDF5's algorithm one word at a time (H5checksum.c, H5_checksum_fletcher32): the words
 * big-endian, a last odd byte as its high half; both sums folded after every 360 words, after
 * the odd byte, and once more at the end. */
static uint32_t fold(uint32_t x) { return (x & 0xffff) + (x >> 16); }
static uint32_t reference_fletcher32(const unsigned char *d, size_t n) {
  uint32_t s1 = 0, s2 = 0;
  size_t w = 0;
  for (size_t i = 0; i + 1 < n; i += 2) {
    s1 += (uint32_t)d[i] << 8 | d[i + 1];
    s2 += s1;
    if (++w == 360 || i + 3 >= n) s1 = fold(s1), s2 = fold(s2), w = 0; /* a block ends */
  }
  if (n % 2) {
    s1 += (uint32_t)d[n - 1] << 8;
    s2 += s1;
    s1 = fold(s1), s2 = fold(s2);
  }
  return fold(s2) << 16 | fold(s1);
}

static void test_checksum(void) {
  const size_t big = 51 * 199 * 8 + 1; /* an /h2 chunk of the shipped grid, and one byte more */
  unsigned char *r = malloc(big), *ff = malloc(big);
  uint64_t x = 0x9E3779B97F4A7C15ull;
  for (size_t i = 0; i < big; i++) x = x * 6364136223846793005ull + 1442695040888963407ull, r[i] = (unsigned char)(x >> 56);
  memset(ff, 0xFF, big);
  int bad = 0, n = 0;
  for (size_t len = 0; len <= 1500; len++, n += 2)
    bad += (db_fletcher32(r, len) != reference_fletcher32(r, len)) + (db_fletcher32(ff, len) != reference_fletcher32(ff, len));
  for (size_t len = big - 1; len <= big; len++, n += 2)
    bad += (db_fletcher32(r, len) != reference_fletcher32(r, len)) + (db_fletcher32(ff, len) != reference_fletcher32(ff, len));
  EWDLS_CHECK(bad == 0, "Fletcher-32 differs from HDF5's algorithm in %d of %d cases", bad, n);
  free(r);
  free(ff);
}

#define R 6
#define C1 7
#define C2 9

/* A data set [R][C1][C2] of doubles with one chunk per row and the filters asked for. */
static int write_set(hid_t f, const char *name, int shuffle_deflate, const double *v) {
  const hsize_t dims[3] = {R, C1, C2}, chunk[3] = {1, C1, C2};
  hid_t sp = H5Screate_simple(3, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
  int rc = H5Pset_chunk(dcpl, 3, chunk) < 0 || (shuffle_deflate && (H5Pset_shuffle(dcpl) < 0 || H5Pset_deflate(dcpl, 6) < 0)) ||
           H5Pset_fletcher32(dcpl) < 0;
  hid_t d = rc ? -1 : H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  rc = d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
  if (d >= 0) H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(sp);
  return rc;
}

/* db_rows_direct on data set name of file p, rows first .. first+count-1. */
static int direct_on(const char *p, const char *name, size_t first, size_t count, double *buf) {
  hid_t f = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT), d = f >= 0 ? H5Dopen2(f, name, H5P_DEFAULT) : -1;
  const size_t dims[3] = {R, C1, C2};
  int rc = d >= 0 ? db_rows_direct(d, dims, 3, first, count, buf) : -2;
  if (d >= 0) H5Dclose(d);
  if (f >= 0) H5Fclose(f);
  return rc;
}

static void test_layouts(const char *dir) {
  char p[256];
  snprintf(p, sizeof p, "%s/rows.h5", dir);
  double v[R * C1 * C2], got[R * C1 * C2];
  for (size_t i = 0; i < R * C1 * C2; i++) v[i] = sin(0.37 * (double)i) * 1e3 + (double)i * 1e-9;
  hid_t f = H5Fcreate(p, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  int rc = f < 0 || write_set(f, "/plain", 0, v) || write_set(f, "/packed", 1, v);
  if (f >= 0) {
    const int version = EWDLS_DB_SCHEMA_VERSION; /* what ewdls_db_open asks of a database */
    hid_t sp = H5Screate(H5S_SCALAR), a = H5Acreate2(f, "schema_version", H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    rc = rc || a < 0 || H5Awrite(a, H5T_NATIVE_INT, &version) < 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Fclose(f);
  }
  EWDLS_CHECK(rc == 0, "writing the test file");
  if (rc) return;
  const size_t row = C1 * C2;
  EWDLS_CHECK(direct_on(p, "/plain", 1, 4, got) == 1 && memcmp(got, v + row, 4 * row * sizeof *v) == 0,
              "the one-chunk-per-row Fletcher-32 layout read directly");
  EWDLS_CHECK(direct_on(p, "/packed", 1, 4, got) == 0, "a shuffled, deflated data set taken by the direct path");
  ewdls_db *db = NULL;
  int s = ewdls_db_open(p, &db), nread = 0;
  EWDLS_CHECK(s == 0, "open: %s", ewdls_status_message());
  for (size_t first = 0; !s && first < R; first++)
    for (size_t count = 1; !s && first + count <= R; count++) {
      memset(got, 0, sizeof got);
      s = ewdls_db_read_rows(db, "/plain", first, count, got);
      EWDLS_CHECK(s == 0 && memcmp(got, v + first * row, count * row * sizeof *v) == 0, "/plain rows %zu+%zu: %s",
                  first, count, ewdls_status_message());
      memset(got, 0, sizeof got);
      s = ewdls_db_read_rows(db, "/packed", first, count, got);
      EWDLS_CHECK(s == 0 && memcmp(got, v + first * row, count * row * sizeof *v) == 0, "/packed rows %zu+%zu: %s",
                  first, count, ewdls_status_message());
      nread++;
    }
  EWDLS_CHECK(nread == R * (R + 1) / 2, "read %d of the %d row ranges", nread, R * (R + 1) / 2);
  ewdls_db_close(db);
  /* one byte of the third chunk (row 2) changed */
  haddr_t addr[R];
  hsize_t size[R];
  const int nch = chunks_of(p, "/plain", addr, size, R);
  EWDLS_CHECK(nch == R, "chunks of /plain: %d", nch);
  if (nch != R) return;
  unsigned char *bytes = NULL;
  size_t nb = 0;
  int which = -1;
  hid_t ff = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT), dd = H5Dopen2(ff, "/plain", H5P_DEFAULT), sp = H5Dget_space(dd);
  for (int k = 0; k < nch; k++) { /* the chunk of row 2 */
    hsize_t off[3];
    unsigned mask;
    haddr_t a;
    hsize_t sz;
    if (H5Dget_chunk_info(dd, sp, (hsize_t)k, off, &mask, &a, &sz) >= 0 && off[0] == 2) which = k;
  }
  H5Sclose(sp), H5Dclose(dd), H5Fclose(ff);
  EWDLS_CHECK(which >= 0 && read_bytes(p, &bytes, &nb) == 0, "locating row 2's chunk");
  if (which < 0 || !bytes) return;
  const size_t at = (size_t)addr[which] + 100;
  EWDLS_CHECK(patch_byte(p, at, (unsigned char)(bytes[at] ^ 0x10)) == 0, "patching the chunk");
  free(bytes);
  EWDLS_CHECK(direct_on(p, "/plain", 1, 3, got) == 0, "a damaged chunk accepted by the direct path");
  EWDLS_CHECK(direct_on(p, "/plain", 3, 2, got) == 1, "the undamaged rows refused");
  s = ewdls_db_open(p, &db);
  if (!s) s = ewdls_db_read_rows(db, "/plain", 1, 3, got);
  EWDLS_CHECK(s == EWDLS_EFORMAT && strstr(ewdls_status_message(), "checksum"), "damaged chunk: status %d '%s'", s,
              ewdls_status_message());
  ewdls_db_close(db);
  ewdls_status_clear();
}

/* The shipped database: /h2/S2_dist rows read directly against the whole data set by H5Dread. */
static void test_shipped(void) {
  ewdls_db *db = NULL;
  double *all = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank = 0;
  int s = ewdls_db_open(EWDLS_SOURCE_DIR "/tables/ewdls.h5", &db);
  if (!s) s = ewdls_db_read(db, "/h2/S2_dist", &all, dims, &rank);
  EWDLS_CHECK(s == 0 && rank == 3, "shipped /h2/S2_dist: %s", ewdls_status_message());
  if (!s && rank == 3) {
    const size_t row = dims[1] * dims[2];
    double *got = malloc(dims[0] * row * sizeof *got);
    s = ewdls_db_read_rows(db, "/h2/S2_dist", 3, 8, got);
    EWDLS_CHECK(s == 0 && memcmp(got, all + 3 * row, 8 * row * sizeof *got) == 0,
                "shipped rows 3..10 differ from the whole read: %s", ewdls_status_message());
    free(got);
  }
  free(all);
  ewdls_db_close(db);
}

int main(void) {
  ewdls_status_init();
  char dir[] = "/tmp/test_db_rows.XXXXXX";
  if (!mkdtemp(dir)) return EXIT_FAILURE;
  test_checksum();
  test_layouts(dir);
  test_shipped();
  char p[300];
  snprintf(p, sizeof p, "%s/rows.h5", dir);
  remove(p);
  rmdir(dir);
  return ewdls_test_finish();
}
