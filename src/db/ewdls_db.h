/* ewdls_db.h: the generic HDF5 database layer (no physics in here).
 *
 * A database is one HDF5 file holding groups ("/single_sphere", "/g1", ...) of
 * double-precision datasets.  Layout conventions (docs/database.md):
 *
 *   - grid axes are 1-D datasets of their own (attribute kind = "axis"), finite and
 *     strictly monotonic;
 *   - data datasets (kind = "data") have rank 1..EWDLS_DB_MAX_RANK; attribute "axes"
 *     is an array of `rank` strings, the absolute paths of the axis dataset of each
 *     dimension (slowest-varying first, C order);
 *   - an optional error dataset NAME_err (kind = "error") of the same shape and axes
 *     holds the absolute error estimate of NAME, in the same units;
 *   - every dataset has string attributes "units" and "description";
 *   - every dataset is chunked and every chunk carries a Fletcher-32 checksum, so
 *     corrupted data fails to read (EWDLS_EFORMAT) instead of returning garbage; chunk
 *     shape and shuffle + deflate follow the writer's ewdls_db_layout (default: chunks of
 *     at most 32768 values, shuffle + deflate);
 *   - root attributes: "schema_version" (integer, EWDLS_DB_SCHEMA_VERSION),
 *     "program", "program_version", "git_commit", "created" (ISO-8601 UTC),
 *     "parameters" (free-form string, e.g. JSON of the generation settings).
 *
 * Writing builds the file in memory (HDF5 core driver) and ewdls_db_writer_commit
 * writes it to a temporary file final_path + ".tmp.<pid>" (created by _alloc), checks
 * every write, fsync and close, reads the file back (bytes, then every dataset against
 * a hash of what was put) and only then rename()s it over final_path, so final_path
 * only ever names a complete, verified database (the old one, or the new one).  Any
 * failure leaves the old file byte-identical (ewdls_file.h, docs/database.md).
 *
 * Conventions as in ewdls_status.h: functions return EWDLS_SUCCESS or a status code
 * with a message (ewdls_status_message()); they never abort and never print (HDF5's
 * own error printing is switched off during every call and restored afterwards).
 * Paths are absolute HDF5 paths ("/g1/G1_perp"); "/" names the root group.
 * Buffers and strings returned through pointer arguments are malloc'd and owned by
 * the caller: free() them (string lists with ewdls_db_strings_free()).
 * Handles are not thread-safe (serial HDF5): use one thread at a time.
 */
#ifndef EWDLS_DB_H
#define EWDLS_DB_H

#include <stddef.h>
#include <stdio.h>

/* Version of the layout conventions above.  Readers accept exactly this version;
 * bump it whenever a change would make old readers misinterpret new files. */
#define EWDLS_DB_SCHEMA_VERSION 2

/* Highest rank of a data dataset. */
#define EWDLS_DB_MAX_RANK 4

typedef struct ewdls_db_writer ewdls_db_writer;
typedef struct ewdls_db ewdls_db;

/* ------------------------------------------------------------------ writing */

/* Start a new database that will be renamed to final_path on commit.  Creates (or
 * truncates) final_path + ".tmp.<pid>" and writes root attribute schema_version.
 * EWDLS_EINVAL if final_path is a directory or another non-regular file (FIFO,
 * device); EWDLS_EIO if the temporary file cannot be created.  Sets SIGXFSZ to ignored
 * (if it had its default action) so that exceeding the file-size limit is a failed
 * write (EFBIG), not the end of the process. */
int ewdls_db_writer_alloc(const char *final_path, ewdls_db_writer **w);

/* Root provenance attributes "program", "program_version", "git_commit",
 * "parameters" (NULL is stored as "") and "created" (the current UTC time, ISO-8601,
 * e.g. "2024-05-01T12:34:56Z").  Mandatory: commit fails without it. */
int ewdls_db_writer_set_provenance(ewdls_db_writer *w, const char *program,
                                   const char *program_version, const char *git_commit,
                                   const char *parameters);

/* Create group `path` and any missing parents (datasets create their parents
 * automatically; this is for empty groups or groups with a description).
 * description may be NULL (no attribute).  Succeeds if the group already exists. */
int ewdls_db_writer_add_group(ewdls_db_writer *w, const char *path, const char *description);

/* A grid axis: 1-D dataset of n >= 1 finite, strictly monotonic values. */
int ewdls_db_writer_put_axis(ewdls_db_writer *w, const char *path, size_t n,
                             const double *values, const char *units,
                             const char *description);

/* A data dataset of the given rank (1..EWDLS_DB_MAX_RANK) and dims (all >= 1), values
 * in C order.  axes[i] is the path of an axis already written by this writer whose
 * length is dims[i].  err (may be NULL) has the same shape, values >= 0 or NaN, and is
 * stored as path + "_err".  Names ending in "_err" are reserved for error datasets.
 * units and description are non-empty ("1" for dimensionless). */
int ewdls_db_writer_put(ewdls_db_writer *w, const char *path, int rank, const size_t *dims,
                        const char *const *axes, const double *data, const double *err,
                        const char *units, const char *description);

/* Storage of a data set and its error data set (docs/database.md, "Layout"), for data
 * that are read in slices or that do not compress: chunk[i] is the chunk's extent along
 * dimension i (0, or more than the dimension: the whole dimension), so {1, 0, 0} stores
 * a rank-3 grid as one chunk per index of its first axis.  compress_data and
 * compress_err switch shuffle + deflate on (1) or off (0) for NAME and NAME_err.
 * Fletcher-32 is on every chunk whatever the layout. */
typedef struct {
  size_t chunk[EWDLS_DB_MAX_RANK];
  int compress_data, compress_err;
} ewdls_db_layout;

/* ewdls_db_writer_put with an explicit layout (NULL: the default of ewdls_db_writer_put:
 * chunks of at most 32768 values, halving the longest dimension; shuffle + deflate). */
int ewdls_db_writer_put_layout(ewdls_db_writer *w, const char *path, int rank, const size_t *dims,
                               const char *const *axes, const double *data, const double *err,
                               const char *units, const char *description,
                               const ewdls_db_layout *layout);

/* Set (or overwrite) an attribute on the root ("/"), a group or a dataset.
 * "schema_version" is reserved. */
int ewdls_db_writer_set_attr_string(ewdls_db_writer *w, const char *obj_path,
                                    const char *name, const char *value);
int ewdls_db_writer_set_attr_double(ewdls_db_writer *w, const char *obj_path,
                                    const char *name, double value);

/* Write the file image to the temporary file, fsync and close it, read it back and
 * compare (bytes, and every dataset's values with what was put), rename() it to
 * final_path (atomically replacing any existing file) and fsync the directory.  On any
 * failure (EWDLS_EIO: e.g. ENOSPC, EFBIG; also when an earlier put failed with EIO or
 * ENOMEM) the temporary file is removed and final_path is left untouched.  The writer
 * accepts no further puts; it must still be freed. */
int ewdls_db_writer_commit(ewdls_db_writer *w);

/* Free the writer; if it was not committed, close and remove the temporary file
 * (final_path is never touched).  NULL is allowed. */
void ewdls_db_writer_free(ewdls_db_writer *w);

/* Path of the temporary file (valid until ewdls_db_writer_free). */
const char *ewdls_db_writer_temp_path(const ewdls_db_writer *w);

/* ------------------------------------------------------------------ reading */

/* Open a database read-only, without HDF5 file locks (files are only ever replaced,
 * never modified in place).  EWDLS_EIO: missing/unreadable file, a directory or another
 * non-regular file (a FIFO would block forever); EWDLS_EFORMAT: not
 * HDF5, corrupted or truncated, no schema_version, or schema_version !=
 * EWDLS_DB_SCHEMA_VERSION.  Only the root attribute schema_version is read here. */
int ewdls_db_open(const char *path, ewdls_db **db);

/* Close; NULL is allowed. */
void ewdls_db_close(ewdls_db *db);

/* 1 if a group or dataset exists at path, else 0 (also for malformed paths). */
int ewdls_db_has(const ewdls_db *db, const char *path);

/* Rank and dimensions of a dataset without reading it (dims[rank..] are set to 0). */
int ewdls_db_shape(const ewdls_db *db, const char *path, size_t dims[EWDLS_DB_MAX_RANK],
                   int *rank);

/* Read a whole dataset (axis, data or error) into a malloc'd array of doubles in C
 * order.  EWDLS_EINVAL: no such dataset; EWDLS_EFORMAT: not a floating-point dataset
 * of rank 1..EWDLS_DB_MAX_RANK, or a checksum/decompression failure (corruption). */
int ewdls_db_read(const ewdls_db *db, const char *path, double **data,
                  size_t dims[EWDLS_DB_MAX_RANK], int *rank);

/* Read the error dataset path + "_err" (EWDLS_EINVAL if there is none). */
int ewdls_db_read_err(const ewdls_db *db, const char *path, double **err,
                      size_t dims[EWDLS_DB_MAX_RANK], int *rank);

/* Rows [first, first + count) of dimension 0 of a floating-point dataset into buf
 * (count x the other dimensions, C order; the caller's array): a hyperslab, so only
 * the chunks holding those rows are read (one row per chunk: the /h2 layout,
 * docs/database.md "Layout"; in that layout with values uncompressed the stored chunks
 * are read as they are and their Fletcher-32 checksums verified here, the same doubles
 * and the same checks, src/db/db_rows.h).  EWDLS_EINVAL: no such dataset or rows
 * outside it; EWDLS_EFORMAT as ewdls_db_read. */
int ewdls_db_read_rows(const ewdls_db *db, const char *path, size_t first, size_t count, double *buf);

/* A second handle on the same open file (not on its path: a file replaced under the
 * path since db was opened does not matter), valid after db is closed; for readers
 * that read lazily (src/gamma).  Free it with ewdls_db_close. */
int ewdls_db_reopen(const ewdls_db *db, ewdls_db **out);

/* How a dataset is stored: its chunk shape (chunk[rank..] = 0; all 0 if not chunked) and
 * the filters present (1/0). */
typedef struct {
  int rank;
  size_t chunk[EWDLS_DB_MAX_RANK];
  int shuffle, deflate, fletcher32;
} ewdls_db_storage;

int ewdls_db_storage_of(const ewdls_db *db, const char *path, ewdls_db_storage *out);

/* The axis paths of a data (or error) dataset, one per dimension. */
int ewdls_db_axes(const ewdls_db *db, const char *path, char ***axes, size_t *n);

/* A string attribute of the root ("/"), a group or a dataset, as a malloc'd string.
 * EWDLS_EINVAL if absent; EWDLS_EFORMAT if it is not a scalar string. */
int ewdls_db_get_attr_string(const ewdls_db *db, const char *obj_path, const char *name,
                             char **value);

/* A numeric (integer or floating-point) scalar attribute, converted to double. */
int ewdls_db_get_attr_double(const ewdls_db *db, const char *obj_path, const char *name,
                             double *value);

/* Absolute paths of all datasets in the file, sorted by name (depth-first). */
int ewdls_db_list(const ewdls_db *db, char ***paths, size_t *n);

/* Names of the attributes of an object, sorted by name. */
int ewdls_db_list_attrs(const ewdls_db *db, const char *obj_path, char ***names, size_t *n);

/* Compare NEW (b) with OLD (a): a line on `report` for every data set of OLD missing
 * from NEW ("missing from NEW"), and for every data set of NEW that is missing from OLD
 * ("added"), changed shape, or has values with |new - old| > err_old + err_new (any
 * change, if either lacks error data sets or the error is NaN).  *moved = 1 if any line
 * was written. */
int ewdls_db_diff(const ewdls_db *a, const ewdls_db *b, FILE *report, int *moved);

/* The error estimates of NEW (b) against those of OLD (a), for every data set both hold
 * with error data of the same shape: a line on `report` for each data set whose estimate
 * grew beyond factor (>= 1) times the old one at some point (an estimate that became
 * unknown, NaN, grew; an old unknown one is skipped), then one line with the largest
 * ratio new/old over all of them.  *grew = 1 if any data set grew.  The nightly check
 * that a change of the generator made no number less certain (docs/generator.md "diff"). */
int ewdls_db_diff_errors(const ewdls_db *a, const ewdls_db *b, double factor, FILE *report, int *grew);

/* Free a list returned by ewdls_db_list / ewdls_db_list_attrs / ewdls_db_axes. */
void ewdls_db_strings_free(char **strings, size_t n);

#endif
