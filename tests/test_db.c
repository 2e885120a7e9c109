/* test_db.c: the generic HDF5 database layer (src/db).
 *
 * Round trips of axes, 1-D/3-D/4-D data, error datasets and attributes; atomic
 * write (temporary file, abort, replace); and the failure paths: missing file,
 * non-HDF5 file, wrong schema version, truncated copies, a flipped byte inside a
 * data chunk (Fletcher-32), and a seeded fuzz loop of single-byte corruptions.
 * All reference values are exact: HDF5 stores IEEE doubles bit for bit, so data are
 * compared with ==.
 */
#define _POSIX_C_SOURCE 200809L

#include "ewdls_db.h"
#include "ewdls_status.h"
#include "ewdls_test.h"
#include "ewdls_test_files.h"

#include <dirent.h>
#include <hdf5.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmpdir[64];

static void path_in(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/%s", tmpdir, name);
}

static int file_exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* Number of directory entries containing ".tmp." (leftover temporary files). */
static int count_temp_files(void) {
  DIR *d = opendir(tmpdir);
  int n = 0;
  if (!d) return -1;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp.")) n++;
  closedir(d);
  return n;
}

/* ---------------------------------------------------------------- the sample */

enum { NZ = 5, NRHO = 4, NPHI = 3, B0 = 20, B1 = 20, B2 = 20, B3 = 5 };
static const double z_axis[NZ] = {1.0, 1.5, 2.25, 4.0, 10.0};
static const double rho_axis[NRHO] = {0.0, 0.5, 1.0, 2.0};
static const double phi_axis[NPHI] = {3.0, 2.0, 1.0}; /* decreasing is allowed */
static const char *params_small = "{\"tol\": 1e-8, \"grid\": \"test\"}";

/* Deterministic, non-trivial values (not compressible to nothing). */
static double value(double scale, size_t i) { return scale * (sin(0.7 * (double)i) + 0.01 * (double)i); }
static double error_of(size_t i) { return 1e-12 * (double)(i % 7); }

static double *make(double scale, size_t n) {
  double *a = malloc(n * sizeof *a);
  for (size_t i = 0; i < n; i++) a[i] = value(scale, i);
  return a;
}

static double *make_err(size_t n) {
  double *a = malloc(n * sizeof *a);
  for (size_t i = 0; i < n; i++) a[i] = error_of(i);
  return a;
}

/* Write the sample database to path; with_big adds a 4-D dataset of several chunks.
 * Returns the first failing status. */
static int write_sample(const char *path, double scale, int with_big, const char *params) {
  ewdls_db_writer *w = NULL;
  int s = ewdls_db_writer_alloc(path, &w);
  if (s) return s;
  size_t n3 = (size_t)NZ * NRHO * NPHI;
  double *mu = make(scale, NZ), *mu_err = make_err(NZ);
  double *g1 = make(2 * scale, n3), *g1_err = make_err(n3), *g2 = make(-scale, n3);
  const char *ax1[] = {"/grid/z"};
  const char *ax3[] = {"/grid/z", "/grid/rho", "/grid/phi"};
  size_t d1[] = {NZ}, d3[] = {NZ, NRHO, NPHI};
  if (!s) s = ewdls_db_writer_set_provenance(w, "test_db", "0.1.0", "abcdef123456", params);
  if (!s) s = ewdls_db_writer_put_axis(w, "/grid/z", NZ, z_axis, "a", "wall distance z/a");
  if (!s) s = ewdls_db_writer_put_axis(w, "/grid/rho", NRHO, rho_axis, "a", "lateral distance");
  if (!s) s = ewdls_db_writer_put_axis(w, "/grid/phi", NPHI, phi_axis, "rad", "angle");
  if (!s) s = ewdls_db_writer_add_group(w, "/g1", "pair quantities");
  if (!s) s = ewdls_db_writer_put(w, "/single_sphere/mu_perp", 1, d1, ax1, mu, mu_err, "1",
                                  "normal mobility");
  if (!s) s = ewdls_db_writer_put(w, "/g1/G1_perp", 3, d3, ax3, g1, g1_err, "a^3", "G1 perp");
  if (!s) s = ewdls_db_writer_put(w, "/g1/G1_par", 3, d3, ax3, g2, NULL, "a^3", "G1 par");
  if (!s) s = ewdls_db_writer_set_attr_double(w, "/g1", "tolerance", 1e-8);
  if (!s) s = ewdls_db_writer_set_attr_string(w, "/", "note", "hello, wall");
  if (!s) s = ewdls_db_writer_set_attr_string(w, "/g1/G1_par", "method", "Richardson");
  if (!s && with_big) {
    double a0[B0], a1[B1], a2[B2], a3[B3];
    for (int i = 0; i < B0; i++) a0[i] = a1[i] = a2[i] = i;
    for (int i = 0; i < B3; i++) a3[i] = -i;
    const char *ax4[] = {"/big/a0", "/big/a1", "/big/a2", "/big/a3"};
    size_t d4[] = {B0, B1, B2, B3};
    double *big = make(scale, (size_t)B0 * B1 * B2 * B3);
    s = ewdls_db_writer_put_axis(w, "/big/a0", B0, a0, "1", "index 0");
    if (!s) s = ewdls_db_writer_put_axis(w, "/big/a1", B1, a1, "1", "index 1");
    if (!s) s = ewdls_db_writer_put_axis(w, "/big/a2", B2, a2, "1", "index 2");
    if (!s) s = ewdls_db_writer_put_axis(w, "/big/a3", B3, a3, "1", "index 3");
    if (!s) s = ewdls_db_writer_put(w, "/big/B4", 4, d4, ax4, big, NULL, "1", "4-D test data");
    free(big);
  }
  if (!s) s = ewdls_db_writer_commit(w);
  ewdls_db_writer_free(w);
  free(mu);
  free(mu_err);
  free(g1);
  free(g1_err);
  free(g2);
  return s;
}

/* Compare a dataset with value(scale, i) (or error_of(i) when err). */
static int dataset_is(const ewdls_db *db, const char *path, int want_rank, const size_t *want_dims,
                      double scale, int err) {
  double *d = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank = 0;
  int s = err ? ewdls_db_read_err(db, path, &d, dims, &rank) : ewdls_db_read(db, path, &d, dims, &rank);
  if (s) return 0;
  int ok = rank == want_rank;
  size_t n = 1;
  for (int i = 0; ok && i < rank; i++) {
    ok = dims[i] == want_dims[i];
    n *= dims[i];
  }
  for (int i = rank; ok && i < EWDLS_DB_MAX_RANK; i++) ok = dims[i] == 0;
  for (size_t i = 0; ok && i < n; i++) ok = d[i] == (err ? error_of(i) : value(scale, i));
  free(d);
  return ok;
}

static int attr_is(const ewdls_db *db, const char *obj, const char *name, const char *want) {
  char *v = NULL;
  int s = ewdls_db_get_attr_string(db, obj, name, &v);
  int ok = s == EWDLS_SUCCESS && strcmp(v, want) == 0;
  free(v);
  return ok;
}

static int axis_is(const ewdls_db *db, const char *path, size_t n, const double *want) {
  double *d = NULL;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank = 0;
  if (ewdls_db_read(db, path, &d, dims, &rank)) return 0;
  int ok = rank == 1 && dims[0] == n;
  for (size_t i = 0; ok && i < n; i++) ok = d[i] == want[i];
  free(d);
  return ok;
}

/* ---------------------------------------------------------------------- tests */

static void test_round_trip(void) {
  char p[128];
  path_in(p, sizeof p, "sample.h5");
  /* the longest string attribute allowed (60000 bytes) */
  char *params_big = malloc(60001);
  for (int i = 0; i < 60000; i++) params_big[i] = (char)('a' + i % 26);
  params_big[60000] = '\0';
  int s = write_sample(p, 1.0, 1, params_big);
  EWDLS_CHECK(s == EWDLS_SUCCESS, "write_sample: %s", ewdls_status_message());
  EWDLS_CHECK(file_exists(p), "committed file missing");
  EWDLS_CHECK(count_temp_files() == 0, "temporary file left after commit");

  ewdls_db *db = NULL;
  s = ewdls_db_open(p, &db);
  EWDLS_CHECK(s == EWDLS_SUCCESS && db, "open: %s", ewdls_status_message());
  if (!db) {
    free(params_big);
    return;
  }
  double v = 0;
  EWDLS_CHECK(ewdls_db_get_attr_double(db, "/", "schema_version", &v) == 0 &&
                  v == EWDLS_DB_SCHEMA_VERSION, "schema_version %g", v);
  EWDLS_CHECK(attr_is(db, "/", "program", "test_db"), "program");
  EWDLS_CHECK(attr_is(db, "/", "program_version", "0.1.0"), "program_version");
  EWDLS_CHECK(attr_is(db, "/", "git_commit", "abcdef123456"), "git_commit");
  EWDLS_CHECK(attr_is(db, "/", "parameters", params_big), "60000-byte parameters string");
  EWDLS_CHECK(attr_is(db, "/", "note", "hello, wall"), "root note");
  char *created = NULL;
  EWDLS_CHECK(ewdls_db_get_attr_string(db, "/", "created", &created) == 0 && strlen(created) == 20 &&
                  created[4] == '-' && created[10] == 'T' && created[19] == 'Z',
              "created '%s'", created ? created : "(null)");
  free(created);
  EWDLS_CHECK(ewdls_db_get_attr_double(db, "/g1", "tolerance", &v) == 0 && v == 1e-8, "tolerance");
  EWDLS_CHECK(attr_is(db, "/g1", "description", "pair quantities"), "group description");
  EWDLS_CHECK(attr_is(db, "/g1/G1_par", "method", "Richardson"), "dataset attribute");
  EWDLS_CHECK(attr_is(db, "/g1/G1_perp", "units", "a^3"), "units");
  EWDLS_CHECK(attr_is(db, "/g1/G1_perp", "description", "G1 perp"), "description");
  EWDLS_CHECK(attr_is(db, "/g1/G1_perp", "kind", "data"), "kind data");
  EWDLS_CHECK(attr_is(db, "/g1/G1_perp_err", "kind", "error"), "kind error");
  EWDLS_CHECK(attr_is(db, "/g1/G1_perp_err", "units", "a^3"), "error units");
  EWDLS_CHECK(attr_is(db, "/grid/z", "kind", "axis"), "kind axis");
  EWDLS_CHECK(attr_is(db, "/grid/z", "units", "a"), "axis units");
  EWDLS_CHECK(ewdls_db_get_attr_string(db, "/g1", "tolerance", &created) == EWDLS_EFORMAT,
              "numeric attribute read as string");
  EWDLS_CHECK(ewdls_db_get_attr_double(db, "/", "program", &v) == EWDLS_EFORMAT,
              "string attribute read as number");
  EWDLS_CHECK(ewdls_db_get_attr_string(db, "/", "nonexistent", &created) == EWDLS_EINVAL,
              "missing attribute");
  EWDLS_CHECK(ewdls_db_get_attr_string(db, "/nope", "units", &created) == EWDLS_EINVAL,
              "attribute of missing object");

  EWDLS_CHECK(axis_is(db, "/grid/z", NZ, z_axis), "axis z");
  EWDLS_CHECK(axis_is(db, "/grid/rho", NRHO, rho_axis), "axis rho");
  EWDLS_CHECK(axis_is(db, "/grid/phi", NPHI, phi_axis), "axis phi");
  size_t d1[] = {NZ}, d3[] = {NZ, NRHO, NPHI}, d4[] = {B0, B1, B2, B3};
  EWDLS_CHECK(dataset_is(db, "/single_sphere/mu_perp", 1, d1, 1.0, 0), "1-D data");
  EWDLS_CHECK(dataset_is(db, "/single_sphere/mu_perp", 1, d1, 1.0, 1), "1-D error");
  EWDLS_CHECK(dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 0), "3-D data");
  EWDLS_CHECK(dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 1), "3-D error");
  EWDLS_CHECK(dataset_is(db, "/g1/G1_par", 3, d3, -1.0, 0), "3-D data without error");
  EWDLS_CHECK(dataset_is(db, "/big/B4", 4, d4, 1.0, 0), "4-D multi-chunk data");

  size_t dims[EWDLS_DB_MAX_RANK];
  int rank = 0;
  double *d = NULL;
  EWDLS_CHECK(ewdls_db_shape(db, "/g1/G1_perp", dims, &rank) == 0 && rank == 3 && dims[0] == NZ &&
                  dims[1] == NRHO && dims[2] == NPHI && dims[3] == 0, "shape");
  EWDLS_CHECK(ewdls_db_read_err(db, "/g1/G1_par", &d, dims, &rank) == EWDLS_EINVAL && !d,
              "read_err without error dataset");
  EWDLS_CHECK(ewdls_db_read(db, "/g1/missing", &d, dims, &rank) == EWDLS_EINVAL && !d,
              "read missing dataset");
  EWDLS_CHECK(strstr(ewdls_status_message(), "/g1/missing") != NULL, "message names the dataset");
  EWDLS_CHECK(ewdls_db_read(db, "/nogroup/x", &d, dims, &rank) == EWDLS_EINVAL, "missing group");
  EWDLS_CHECK(ewdls_db_read(db, "/g1", &d, dims, &rank) == EWDLS_EINVAL, "read a group");
  EWDLS_CHECK(ewdls_db_read(db, "g1/G1_perp", &d, dims, &rank) == EWDLS_EINVAL, "relative path");

  EWDLS_CHECK(ewdls_db_has(db, "/g1/G1_perp") == 1, "has dataset");
  EWDLS_CHECK(ewdls_db_has(db, "/g1/G1_perp_err") == 1, "has error dataset");
  EWDLS_CHECK(ewdls_db_has(db, "/g1/G1_par_err") == 0, "no error dataset");
  EWDLS_CHECK(ewdls_db_has(db, "/g1") == 1 && ewdls_db_has(db, "/") == 1, "has group/root");
  EWDLS_CHECK(ewdls_db_has(db, "/x/y/z") == 0 && ewdls_db_has(db, "//g1") == 0 &&
                  ewdls_db_has(db, "/g1/") == 0 && ewdls_db_has(db, NULL) == 0, "has: absent/malformed");

  char **axes = NULL;
  size_t na = 0;
  EWDLS_CHECK(ewdls_db_axes(db, "/g1/G1_perp", &axes, &na) == 0 && na == 3 &&
                  strcmp(axes[0], "/grid/z") == 0 && strcmp(axes[1], "/grid/rho") == 0 &&
                  strcmp(axes[2], "/grid/phi") == 0, "axes of G1_perp");
  ewdls_db_strings_free(axes, na);
  EWDLS_CHECK(ewdls_db_axes(db, "/g1/G1_perp_err", &axes, &na) == 0 && na == 3 &&
                  strcmp(axes[2], "/grid/phi") == 0, "axes of G1_perp_err");
  ewdls_db_strings_free(axes, na);
  EWDLS_CHECK(ewdls_db_axes(db, "/grid/z", &axes, &na) == EWDLS_EINVAL && !axes, "axis has no axes");

  static const char *want_list[] = {
      "/big/B4", "/big/a0", "/big/a1", "/big/a2", "/big/a3", "/g1/G1_par", "/g1/G1_perp",
      "/g1/G1_perp_err", "/grid/phi", "/grid/rho", "/grid/z", "/single_sphere/mu_perp",
      "/single_sphere/mu_perp_err"};
  size_t nw = sizeof want_list / sizeof *want_list;
  char **list = NULL;
  size_t nl = 0;
  s = ewdls_db_list(db, &list, &nl);
  int same = s == 0 && nl == nw;
  for (size_t i = 0; same && i < nl; i++) same = strcmp(list[i], want_list[i]) == 0;
  EWDLS_CHECK(same, "list: %zu datasets", nl);
  ewdls_db_strings_free(list, nl);

  static const char *want_root[] = {"created", "git_commit", "note", "parameters", "program",
                                    "program_version", "schema_version"};
  s = ewdls_db_list_attrs(db, "/", &list, &nl);
  same = s == 0 && nl == 7;
  for (size_t i = 0; same && i < nl; i++) same = strcmp(list[i], want_root[i]) == 0;
  EWDLS_CHECK(same, "root attributes: %zu", nl);
  ewdls_db_strings_free(list, nl);
  s = ewdls_db_list_attrs(db, "/g1/G1_perp", &list, &nl);
  EWDLS_CHECK(s == 0 && nl == 4 && strcmp(list[0], "axes") == 0, "dataset attributes: %zu", nl);
  ewdls_db_strings_free(list, nl);

  ewdls_db_close(db);
  ewdls_db_close(NULL);
  free(params_big);
}

static void test_writer_validation(void) {
  char p[128];
  path_in(p, sizeof p, "invalid.h5");
  ewdls_db_writer *w = NULL;
  EWDLS_CHECK(ewdls_db_writer_alloc(p, &w) == 0 && w, "alloc: %s", ewdls_status_message());
  if (!w) return;
  double ax[3] = {0, 1, 2}, bad_ax[3] = {0, 2, 1}, nan_ax[2] = {0, NAN}, data[6] = {0};
  double neg_err[3] = {0, -1, 0};
  size_t d1[] = {3}, d2[] = {3, 2};
  const char *a1[] = {"/x"}, *a2[] = {"/x", "/x"}, *amiss[] = {"/nothere"};
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/x", 3, ax, "1", "x") == 0, "axis");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/x", 3, ax, "1", "x") == EWDLS_EINVAL, "duplicate");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y", 3, bad_ax, "1", "y") == EWDLS_EINVAL, "non-monotonic");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y", 2, nan_ax, "1", "y") == EWDLS_EINVAL, "NaN axis");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y", 0, ax, "1", "y") == EWDLS_EINVAL, "empty axis");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y", 3, ax, "", "y") == EWDLS_EINVAL, "no units");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y", 3, ax, "1", NULL) == EWDLS_EINVAL, "no description");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/y_err", 3, ax, "1", "y") == EWDLS_EINVAL, "_err name");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "y", 3, ax, "1", "y") == EWDLS_EINVAL, "relative path");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/a//b", 3, ax, "1", "y") == EWDLS_EINVAL, "empty component");
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/x/sub", 3, ax, "1", "y") == EWDLS_EINVAL,
              "dataset as a parent group");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/d", 1, d1, a1, data, NULL, "1", "d") == 0, "put 1-D");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 2, d2, a2, data, NULL, "1", "e") == EWDLS_EINVAL,
              "axis length mismatch");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 1, d1, amiss, data, NULL, "1", "e") == EWDLS_EINVAL,
              "missing axis");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 1, d1, (const char *const[]){"/d"}, data, NULL, "1",
                                  "e") == EWDLS_EINVAL, "data used as an axis");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 5, d1, a1, data, NULL, "1", "e") == EWDLS_EINVAL, "rank 5");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 0, d1, a1, data, NULL, "1", "e") == EWDLS_EINVAL, "rank 0");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 1, d1, NULL, data, NULL, "1", "e") == EWDLS_EINVAL, "no axes");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e", 1, d1, a1, data, neg_err, "1", "e") == EWDLS_EINVAL,
              "negative error");
  EWDLS_CHECK(ewdls_db_writer_put(w, "/e_err", 1, d1, a1, data, NULL, "1", "e") == EWDLS_EINVAL,
              "reserved _err name");
  EWDLS_CHECK(ewdls_db_writer_set_attr_double(w, "/", "schema_version", 2) == EWDLS_EINVAL,
              "schema_version reserved");
  EWDLS_CHECK(ewdls_db_writer_set_attr_string(w, "/missing", "a", "b") == EWDLS_EINVAL,
              "attribute on missing object");
  EWDLS_CHECK(ewdls_db_writer_set_attr_string(w, "/d", "a", "1") == 0 &&
                  ewdls_db_writer_set_attr_string(w, "/d", "a", "2") == 0, "overwrite attribute");
  EWDLS_CHECK(ewdls_db_writer_commit(w) == EWDLS_EINVAL, "commit without provenance");
  EWDLS_CHECK(!file_exists(p), "no final file after refused commit");
  EWDLS_CHECK(ewdls_db_writer_set_provenance(w, "t", "v", "c", NULL) == 0, "provenance");
  EWDLS_CHECK(ewdls_db_writer_commit(w) == 0, "commit: %s", ewdls_status_message());
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/z", 3, ax, "1", "z") == EWDLS_EINVAL, "put after commit");
  EWDLS_CHECK(ewdls_db_writer_commit(w) == EWDLS_EINVAL, "double commit");
  ewdls_db_writer_free(w);
  ewdls_db_writer_free(NULL);
  ewdls_db *db = NULL;
  EWDLS_CHECK(ewdls_db_open(p, &db) == 0, "reopen");
  EWDLS_CHECK(attr_is(db, "/d", "a", "2"), "overwritten attribute");
  EWDLS_CHECK(attr_is(db, "/", "parameters", ""), "NULL parameters stored as empty");
  ewdls_db_close(db);
  unlink(p);

  EWDLS_CHECK(ewdls_db_writer_alloc("/nonexistent-dir-ewdls/x.h5", &w) == EWDLS_EIO && !w,
              "alloc in a missing directory");
  EWDLS_CHECK(strstr(ewdls_status_message(), "/nonexistent-dir-ewdls/x.h5") != NULL,
              "message names the path: %s", ewdls_status_message());
}

static void test_abort(void) {
  char p[128];
  path_in(p, sizeof p, "aborted.h5");
  ewdls_db_writer *w = NULL;
  EWDLS_CHECK(ewdls_db_writer_alloc(p, &w) == 0, "alloc");
  if (!w) return;
  char want_tmp[160];
  snprintf(want_tmp, sizeof want_tmp, "%s.tmp.%ld", p, (long)getpid());
  EWDLS_CHECK(strcmp(ewdls_db_writer_temp_path(w), want_tmp) == 0, "temp path %s",
              ewdls_db_writer_temp_path(w));
  double ax[2] = {1, 2};
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/x", 2, ax, "1", "x") == 0, "put");
  EWDLS_CHECK(file_exists(want_tmp), "temporary file exists while writing");
  EWDLS_CHECK(!file_exists(p), "no final file while writing");
  ewdls_db_writer_free(w);
  EWDLS_CHECK(!file_exists(want_tmp), "temporary file removed by free");
  EWDLS_CHECK(!file_exists(p), "no final file after abort");
  EWDLS_CHECK(count_temp_files() == 0, "no temp files left");
}

static void test_replace(void) {
  char p[128];
  path_in(p, sizeof p, "replace.h5");
  size_t d3[] = {NZ, NRHO, NPHI};
  EWDLS_CHECK(write_sample(p, 1.0, 0, params_small) == 0, "first write");
  struct stat st1, st2;
  stat(p, &st1);
  ewdls_db *old = NULL, *db = NULL;
  EWDLS_CHECK(ewdls_db_open(p, &old) == 0, "open old");

  /* a second writer for the same path: until commit, the old file is untouched */
  ewdls_db_writer *w = NULL;
  EWDLS_CHECK(ewdls_db_writer_alloc(p, &w) == 0, "alloc second");
  double ax[2] = {1, 2};
  EWDLS_CHECK(ewdls_db_writer_put_axis(w, "/x", 2, ax, "1", "x") == 0, "put");
  EWDLS_CHECK(ewdls_db_open(p, &db) == 0 && dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 0),
              "old content visible during the second write");
  ewdls_db_close(db);
  db = NULL;
  ewdls_db_writer_free(w);
  EWDLS_CHECK(ewdls_db_open(p, &db) == 0 && dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 0),
              "old content intact after an aborted rewrite");
  ewdls_db_close(db);
  db = NULL;

  EWDLS_CHECK(write_sample(p, 3.0, 0, params_small) == 0, "replacing write");
  stat(p, &st2);
  EWDLS_CHECK(st1.st_ino != st2.st_ino, "replaced by rename (new inode)");
  EWDLS_CHECK(count_temp_files() == 0, "no temp files after replace");
  EWDLS_CHECK(ewdls_db_open(p, &db) == 0 && dataset_is(db, "/g1/G1_perp", 3, d3, 6.0, 0),
              "new content after commit");
  ewdls_db_close(db);
  /* a reader opened before the replacement keeps reading the old, complete file */
  EWDLS_CHECK(dataset_is(old, "/g1/G1_perp", 3, d3, 2.0, 0), "old reader still sees old data");
  ewdls_db_close(old);
  unlink(p);
}

static void test_bad_files(void) {
  char p[128], q[128];
  ewdls_db *db = NULL;
  path_in(p, sizeof p, "missing.h5");
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EIO && !db, "missing file -> EIO");
  EWDLS_CHECK(strstr(ewdls_status_message(), p) != NULL, "message names the path: %s",
              ewdls_status_message());
  EWDLS_CHECK(ewdls_db_open(tmpdir, &db) == EWDLS_EIO && !db, "directory -> EIO");

  path_in(p, sizeof p, "text.h5");
  const char *text = "this is not an HDF5 file\n";
  write_bytes(p, (const unsigned char *)text, strlen(text));
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EFORMAT && !db, "text file -> EFORMAT");
  EWDLS_CHECK(strstr(ewdls_status_message(), p) != NULL, "message names the path");
  write_bytes(p, (const unsigned char *)"", 0);
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EFORMAT && !db, "empty file -> EFORMAT");
  unlink(p);

  path_in(p, sizeof p, "schema.h5");
  EWDLS_CHECK(write_sample(p, 1.0, 0, params_small) == 0, "write");
  EWDLS_CHECK(set_schema_version(p, EWDLS_DB_SCHEMA_VERSION + 1, 0) == 0, "rewrite schema_version");
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EFORMAT && !db, "wrong schema -> EFORMAT");
  char want[64];
  snprintf(want, sizeof want, "schema version %d", EWDLS_DB_SCHEMA_VERSION + 1);
  EWDLS_CHECK(strstr(ewdls_status_message(), want) != NULL, "names the file's version: %s",
              ewdls_status_message());
  snprintf(want, sizeof want, "schema version %d", EWDLS_DB_SCHEMA_VERSION);
  EWDLS_CHECK(strstr(ewdls_status_message(), want) != NULL, "names our version");
  EWDLS_CHECK(set_schema_version(p, 0, 1) == 0, "remove schema_version");
  EWDLS_CHECK(ewdls_db_open(p, &db) == EWDLS_EFORMAT && !db, "no schema -> EFORMAT");
  unlink(p);

  /* truncated copies of a valid file */
  path_in(p, sizeof p, "valid.h5");
  path_in(q, sizeof q, "truncated.h5");
  EWDLS_CHECK(write_sample(p, 1.0, 0, params_small) == 0, "write");
  unsigned char *buf = NULL;
  size_t n = 0;
  EWDLS_CHECK(read_bytes(p, &buf, &n) == 0 && n > 1000, "read back %zu bytes", n);
  size_t cuts[] = {n - 1, n - 8, n / 2, n / 3, 2000, 512, 96, 48, 8};
  for (size_t i = 0; buf && i < sizeof cuts / sizeof *cuts; i++) {
    write_bytes(q, buf, cuts[i]);
    int s = ewdls_db_open(q, &db);
    EWDLS_CHECK(s == EWDLS_EFORMAT && !db, "truncated to %zu of %zu bytes: status %d", cuts[i], n, s);
    ewdls_db_close(db);
    db = NULL;
  }
  free(buf);
  unlink(q);
  unlink(p);
}

static void test_chunk_corruption(void) {
  char p[128], q[128];
  path_in(p, sizeof p, "valid.h5");
  path_in(q, sizeof q, "flipped.h5");
  EWDLS_CHECK(write_sample(p, 1.0, 0, params_small) == 0, "write");
  haddr_t addr = 0;
  hsize_t size = 0;
  int rc = chunks_of(p, "/g1/G1_perp", &addr, &size, 1) == 1 ? 0 : -1;
  unsigned char *buf = NULL;
  size_t n = 0;
  EWDLS_CHECK(rc == 0 && read_bytes(p, &buf, &n) == 0 && size > 16 && addr + size <= n,
              "chunk of /g1/G1_perp at %llu, %llu bytes", (unsigned long long)addr,
              (unsigned long long)size);
  if (!buf || rc) {
    free(buf);
    return;
  }
  /* three deterministic corruptions: first byte, middle, the stored checksum itself */
  size_t where[] = {(size_t)addr, (size_t)(addr + size / 2), (size_t)(addr + size - 1)};
  size_t d3[] = {NZ, NRHO, NPHI};
  for (int k = 0; k < 3; k++) {
    buf[where[k]] ^= 0x5a;
    write_bytes(q, buf, n);
    buf[where[k]] ^= 0x5a;
    ewdls_db *db = NULL;
    int s = ewdls_db_open(q, &db);
    EWDLS_CHECK(s == 0, "metadata intact, open succeeds: %s", ewdls_status_message());
    if (!db) continue;
    double *d = NULL;
    size_t dims[EWDLS_DB_MAX_RANK];
    int rank;
    s = ewdls_db_read(db, "/g1/G1_perp", &d, dims, &rank);
    EWDLS_CHECK(s == EWDLS_EFORMAT && !d, "flipped byte at chunk offset %zu -> EFORMAT (got %d)",
                where[k] - (size_t)addr, s);
    EWDLS_CHECK(strstr(ewdls_status_message(), "checksum") != NULL, "message: %s",
                ewdls_status_message());
    free(d);
    EWDLS_CHECK(dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 1), "other datasets still readable");
    EWDLS_CHECK(dataset_is(db, "/g1/G1_par", 3, d3, -1.0, 0), "other datasets still readable");
    ewdls_db_close(db);
  }
  free(buf);
  unlink(q);
  unlink(p);
}

/* Open and read everything; returns the first failing status, and *same = 1 if all
 * succeeded and everything equals the sample written with scale 1. */
static int read_everything(const char *p, int *same) {
  *same = 0;
  ewdls_db *db = NULL;
  int s = ewdls_db_open(p, &db);
  if (s) return s;
  int ok = 1;
  char **list = NULL;
  size_t nl = 0;
  s = ewdls_db_list(db, &list, &nl);
  for (size_t i = 0; !s && i < nl; i++) {
    double *d = NULL;
    size_t dims[EWDLS_DB_MAX_RANK];
    int rank;
    s = ewdls_db_read(db, list[i], &d, dims, &rank);
    free(d);
    char **attrs = NULL;
    size_t na = 0;
    if (!s) s = ewdls_db_list_attrs(db, list[i], &attrs, &na);
    for (size_t j = 0; !s && j < na; j++) {
      if (strcmp(attrs[j], "axes") == 0) {
        char **axes = NULL;
        size_t nx = 0;
        s = ewdls_db_axes(db, list[i], &axes, &nx);
        ewdls_db_strings_free(axes, nx);
      } else {
        char *v = NULL;
        s = ewdls_db_get_attr_string(db, list[i], attrs[j], &v);
        free(v);
      }
    }
    ewdls_db_strings_free(attrs, na);
  }
  ewdls_db_strings_free(list, nl);
  ok = ok && nl == 8;
  size_t d1[] = {NZ}, d3[] = {NZ, NRHO, NPHI};
  if (!s) {
    ok = ok && dataset_is(db, "/single_sphere/mu_perp", 1, d1, 1.0, 0) &&
         dataset_is(db, "/single_sphere/mu_perp", 1, d1, 1.0, 1) &&
         dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 0) && dataset_is(db, "/g1/G1_perp", 3, d3, 2.0, 1) &&
         dataset_is(db, "/g1/G1_par", 3, d3, -1.0, 0) && axis_is(db, "/grid/z", NZ, z_axis) &&
         axis_is(db, "/grid/rho", NRHO, rho_axis) && axis_is(db, "/grid/phi", NPHI, phi_axis) &&
         attr_is(db, "/", "parameters", params_small) && attr_is(db, "/", "program", "test_db") &&
         attr_is(db, "/g1/G1_perp", "units", "a^3") && attr_is(db, "/grid/z", "units", "a");
    double v = 0;
    ok = ok && ewdls_db_get_attr_double(db, "/g1", "tolerance", &v) == 0 && v == 1e-8;
    char **axes = NULL;
    size_t na = 0;
    ok = ok && ewdls_db_axes(db, "/g1/G1_perp", &axes, &na) == 0 && na == 3 &&
         strcmp(axes[1], "/grid/rho") == 0;
    ewdls_db_strings_free(axes, na);
    *same = ok;
  }
  ewdls_db_close(db);
  return s;
}

/* One fuzz case (run_in_child): the status (0..63) * 2 + same. */
static int fuzz_read(void *path) {
  int same = 0;
  int s = read_everything(path, &same);
  return (s & 63) * 2 + same;
}

/* Seeded single-byte corruptions at random offsets: every open+read returns a status
 * (no crash), and a fully successful read returns exactly the original content. */
static void test_fuzz(void) {
  char p[128], q[128];
  path_in(p, sizeof p, "valid.h5");
  path_in(q, sizeof q, "fuzz.h5");
  EWDLS_CHECK(write_sample(p, 1.0, 0, params_small) == 0, "write");
  int same = 0;
  EWDLS_CHECK(read_everything(p, &same) == 0 && same, "pristine file reads back: %s",
              ewdls_status_message());
  unsigned char *buf = NULL;
  size_t n = 0;
  if (read_bytes(p, &buf, &n) != 0) {
    EWDLS_CHECK(0, "read_bytes");
    return;
  }
  uint64_t state = 0x9e3779b97f4a7c15u; /* xorshift64*, fixed seed: deterministic */
  int errors = 0, intact = 0, silent = 0, bad_status = 0, crashed = 0;
  /* EWDLS_DB_FUZZ=N runs N cases instead of 200 (for longer runs by hand) */
  int iterations = 200;
  const char *env = getenv("EWDLS_DB_FUZZ");
  if (env && atoi(env) > 0) iterations = atoi(env);
  for (int k = 0; k < iterations; k++) {
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    uint64_t r = state * 0x2545f4914f6cdd1du;
    size_t off = (size_t)(r % n);
    unsigned char flip = (unsigned char)(1 + (r >> 32) % 255);
    buf[off] ^= flip;
    write_bytes(q, buf, n);
    buf[off] ^= flip;
    int code = run_in_child(fuzz_read, q);
    if (code < 0) {
      crashed++;
      EWDLS_CHECK(0, "fuzz %d: byte %zu ^ 0x%02x: reader crashed (signal %d)", k, off, flip, -code);
      continue;
    }
    int s = code / 2;
    same = code % 2;
    if (s == EWDLS_SUCCESS) {
      if (same) intact++;
      else silent++;
    } else if (s == EWDLS_EFORMAT || s == EWDLS_EIO || s == EWDLS_EINVAL) {
      errors++;
    } else {
      bad_status++;
    }
    if (s == EWDLS_SUCCESS && !same)
      EWDLS_CHECK(0, "fuzz %d: byte %zu ^ 0x%02x read back silently different data", k, off, flip);
  }
  EWDLS_CHECK(bad_status == 0, "fuzz: %d unexpected statuses", bad_status);
  EWDLS_CHECK(errors + intact + silent + crashed == iterations, "fuzz: all %d cases returned", iterations);
  /* most bytes of the file are checksummed; only unused slack reads back intact */
  EWDLS_CHECK(errors >= iterations / 2, "fuzz: only %d of %d corruptions detected (%d intact)",
              errors, iterations, intact);
  if (getenv("EWDLS_TEST_VERBOSE"))
    fprintf(stderr, "fuzz: file %zu bytes, %d detected, %d harmless, %d silent, %d crashed\n", n,
            errors, intact, silent, crashed);
  free(buf);
  unlink(q);
  unlink(p);
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* the raw-HDF5 helpers above must not print */
  snprintf(tmpdir, sizeof tmpdir, "/tmp/ewdls_test_db.XXXXXX");
  if (!mkdtemp(tmpdir)) {
    fprintf(stderr, "mkdtemp failed\n");
    return EXIT_FAILURE;
  }
  test_round_trip();
  test_writer_validation();
  test_abort();
  test_replace();
  test_bad_files();
  test_chunk_corruption();
  test_fuzz();
  char p[128];
  path_in(p, sizeof p, "sample.h5");
  unlink(p);
  EWDLS_CHECK(rmdir(tmpdir) == 0, "temporary directory %s not empty", tmpdir);
  return ewdls_test_finish();
}
