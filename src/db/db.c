/* db.c: the generic HDF5 database layer (see ewdls_db.h and docs/database.md).
 *
 * Every public function switches HDF5's automatic error printing off on entry and
 * restores the previous handler on exit (quiet_begin / quiet_end), so the library
 * never prints; failures are reported through ewdls_status_set().
 *
 * Robustness against corrupted files rests on checksums: the file is written with
 * the HDF5 1.10 format (superblock v3, version-2 object headers, single-chunk or
 * fixed-array chunk indices), whose metadata all carry Jenkins checksums; attributes
 * and links are kept in the object headers (never in fractal heaps, whose large
 * objects have no checksum); and every dataset chunk carries a Fletcher-32 checksum of
 * its compressed bytes.  So a damaged byte makes H5Fopen / H5Oopen / H5Aread / H5Dread
 * fail, and we turn that into EWDLS_EFORMAT.
 */
#define _POSIX_C_SOURCE 200809L

#include "ewdls_db.h"
#include "db_rows.h"
#include "ewdls_file.h"
#include "ewdls_status.h"

#include <hdf5.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Elements per chunk: 32768 doubles = 256 KiB, well inside HDF5's 1 MiB chunk cache. */
#define CHUNK_ELEMENTS 32768u
#define DEFLATE_LEVEL 6
#define MAX_PATH_LEN 1024u
/* Longest string attribute value we write (bytes, without the terminator).  Keeps every
 * attribute message below HDF5's 64 KiB object-header message limit, so that it is
 * stored in the (checksummed) object header and never as an unchecksummed "huge"
 * object of the dense attribute storage. */
#define MAX_ATTR_STRING 60000u
/* Keep all attributes and links in the object headers ("compact" storage, covered by
 * the header checksums) instead of switching to fractal-heap dense storage. */
#define MAX_COMPACT 65535u
/* Sanity bound on string attributes read from a file (1 GiB would be corruption). */
#define MAX_STRING_BYTES ((size_t)1 << 28)
#define MAX_STRING_COUNT ((size_t)1 << 16)

/* What the writer put into one dataset, to verify the written file against:
 * the number of values and a 64-bit FNV-1a hash of their bytes. */
typedef struct {
  char *path;
  size_t n;
  uint64_t hash;
} written_record;

/* The HDF5 file is built in memory (core driver without backing store) and written to
 * the temporary file only at commit, by ewdls_file_write_all, which checks every
 * system call: HDF5 itself never writes to disk, so a full disk cannot make an HDF5
 * close fail half-way (which leaves the library in a state that crashes at exit). */
struct ewdls_db_writer {
  hid_t file;          /* the in-memory HDF5 file; < 0 once closed (committed or failed) */
  int fd;              /* the temporary file, open for writing until commit; -1 after */
  char *final_path;
  char *temp_path;
  int temp_exists;     /* the temporary file is ours to remove */
  int committed;
  int provenance_set;
  int failed;          /* a write failed: commit refuses */
  written_record *rec;
  size_t nrec, caprec;
};

struct ewdls_db {
  hid_t file;
  char *path;
};

/* ------------------------------------------------------------- HDF5 quietness */

typedef struct {
  H5E_auto2_t func;
  void *data;
  int saved;
} quiet_state;

static quiet_state quiet_begin(void) {
  quiet_state q = {NULL, NULL, 0};
  if (H5Eget_auto2(H5E_DEFAULT, &q.func, &q.data) >= 0) q.saved = 1;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  return q;
}

static void quiet_end(quiet_state q) {
  H5Eclear2(H5E_DEFAULT);
  if (q.saved) H5Eset_auto2(H5E_DEFAULT, q.func, q.data);
}

/* --------------------------------------------------------------- small helpers */

static char *dup_string(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static char *concat(const char *a, const char *b) {
  size_t na = strlen(a), nb = strlen(b);
  char *d = malloc(na + nb + 1);
  if (!d) return NULL;
  memcpy(d, a, na);
  memcpy(d + na, b, nb + 1);
  return d;
}

/* Close an HDF5 id (if open) and mark it closed: 0, or -1 if the close failed (on the
 * write path a failed close is a failed write: HDF5 may flush buffered data there). */
static int close_id(hid_t *id, herr_t (*closer)(hid_t)) {
  int rc = 0;
  if (*id >= 0 && closer(*id) < 0) rc = -1;
  *id = H5I_INVALID_HID;
  return rc;
}

/* An absolute HDF5 path: "/" (if allow_root) or "/a/b" with non-empty components
 * other than "." and "..", no trailing slash. */
static int valid_path(const char *path, int allow_root) {
  if (!path || path[0] != '/') return 0;
  size_t len = strlen(path);
  if (len >= MAX_PATH_LEN) return 0;
  if (len == 1) return allow_root;
  const char *c = path + 1;
  for (;;) {
    const char *end = strchr(c, '/');
    size_t n = end ? (size_t)(end - c) : strlen(c);
    if (n == 0) return 0;
    if ((n == 1 && c[0] == '.') || (n == 2 && c[0] == '.' && c[1] == '.')) return 0;
    if (!end) return 1;
    c = end + 1;
  }
}

static int has_err_suffix(const char *path) {
  size_t n = strlen(path);
  return n >= 4 && strcmp(path + n - 4, "_err") == 0;
}

/* Type of the object at `path` by opening it (H5Oopen + H5Iget_type is the same call
 * in every HDF5 version, unlike H5Oget_info_by_name).  1 and *type set, -1 on failure. */
static int open_type(hid_t file, const char *path, H5O_type_t *type) {
  hid_t o = H5Oopen(file, path, H5P_DEFAULT);
  if (o < 0) return -1;
  H5I_type_t t = H5Iget_type(o);
  H5Oclose(o);
  if (t == H5I_GROUP) *type = H5O_TYPE_GROUP;
  else if (t == H5I_DATASET) *type = H5O_TYPE_DATASET;
  else if (t == H5I_DATATYPE) *type = H5O_TYPE_NAMED_DATATYPE;
  else return -1;
  return 1;
}

/* Does `path` exist in `file`?  1 (and *type set), 0 if not, -1 on an HDF5 failure
 * (which, for a file that opened, means corrupted metadata).  An object that opens exists
 * (every intermediate component resolved to a group on the way): one traversal, the
 * common case (a gamma query makes some 50 of these look-ups, docs/query.md "Cost").
 * Otherwise the path is walked one component at a time, because H5Lexists fails on a
 * missing intermediate group, to tell a missing object (0) from a failure (-1). */
static int object_type(hid_t file, const char *path, H5O_type_t *type) {
  if (strcmp(path, "/") == 0) {
    if (type) *type = H5O_TYPE_GROUP;
    return 1;
  }
  H5O_type_t found;
  if (open_type(file, path, &found) == 1) {
    if (type) *type = found;
    return 1;
  }
  H5Eclear2(H5E_DEFAULT);
  char buf[MAX_PATH_LEN];
  size_t len = strlen(path);
  if (len >= sizeof buf) return 0;
  memcpy(buf, path, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char saved = buf[i];
    buf[i] = '\0';
    htri_t e = H5Lexists(file, buf, H5P_DEFAULT);
    if (e < 0) return -1;
    if (e == 0) return 0;
    if (saved != '\0') {
      /* an intermediate component must resolve to a group */
      H5O_type_t t;
      if (open_type(file, buf, &t) < 0) return -1;
      if (t != H5O_TYPE_GROUP) return 0;
    }
    buf[i] = saved;
  }
  htri_t ok = H5Oexists_by_name(file, path, H5P_DEFAULT);
  if (ok < 0) return -1;
  if (ok == 0) return 0; /* dangling link */
  H5O_type_t t;
  if (open_type(file, path, &t) < 0) return -1;
  if (type) *type = t;
  return 1;
}

/* ------------------------------------------------------ attribute primitives */

static int write_attr_string(hid_t obj, const char *name, const char *value) {
  int rc = -1;
  hid_t type = H5I_INVALID_HID, space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
  htri_t e = H5Aexists(obj, name);
  if (e < 0 || (e > 0 && H5Adelete(obj, name) < 0)) return -1;
  if ((type = H5Tcopy(H5T_C_S1)) < 0) goto done;
  if (H5Tset_size(type, strlen(value) + 1) < 0) goto done;
  if (H5Tset_strpad(type, H5T_STR_NULLTERM) < 0) goto done;
  if (H5Tset_cset(type, H5T_CSET_UTF8) < 0) goto done;
  if ((space = H5Screate(H5S_SCALAR)) < 0) goto done;
  if ((attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT)) < 0) goto done;
  if (H5Awrite(attr, type, value) < 0) goto done;
  rc = 0;
done:
  if (close_id(&attr, H5Aclose) < 0) rc = -1;
  if (close_id(&space, H5Sclose) < 0) rc = -1;
  if (close_id(&type, H5Tclose) < 0) rc = -1;
  return rc;
}

/* A 1-D attribute of n fixed-length strings (length of the longest + 1). */
static int write_attr_string_array(hid_t obj, const char *name, size_t n,
                                   const char *const *values) {
  int rc = -1;
  hid_t type = H5I_INVALID_HID, space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
  size_t width = 1;
  for (size_t i = 0; i < n; i++) {
    size_t l = strlen(values[i]) + 1;
    if (l > width) width = l;
  }
  char *buf = calloc(n, width);
  if (!buf) return -1;
  for (size_t i = 0; i < n; i++) memcpy(buf + i * width, values[i], strlen(values[i]));
  htri_t e = H5Aexists(obj, name);
  if (e < 0 || (e > 0 && H5Adelete(obj, name) < 0)) goto done;
  hsize_t dim = n;
  if ((type = H5Tcopy(H5T_C_S1)) < 0) goto done;
  if (H5Tset_size(type, width) < 0) goto done;
  if (H5Tset_strpad(type, H5T_STR_NULLTERM) < 0) goto done;
  if (H5Tset_cset(type, H5T_CSET_UTF8) < 0) goto done;
  if ((space = H5Screate_simple(1, &dim, NULL)) < 0) goto done;
  if ((attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT)) < 0) goto done;
  if (H5Awrite(attr, type, buf) < 0) goto done;
  rc = 0;
done:
  free(buf);
  if (close_id(&attr, H5Aclose) < 0) rc = -1;
  if (close_id(&space, H5Sclose) < 0) rc = -1;
  if (close_id(&type, H5Tclose) < 0) rc = -1;
  return rc;
}

static int write_attr_scalar(hid_t obj, const char *name, hid_t file_type, hid_t mem_type,
                             const void *value) {
  int rc = -1;
  hid_t space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
  htri_t e = H5Aexists(obj, name);
  if (e < 0 || (e > 0 && H5Adelete(obj, name) < 0)) return -1;
  if ((space = H5Screate(H5S_SCALAR)) < 0) goto done;
  if ((attr = H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT)) < 0) goto done;
  if (H5Awrite(attr, mem_type, value) < 0) goto done;
  rc = 0;
done:
  if (close_id(&attr, H5Aclose) < 0) rc = -1;
  if (close_id(&space, H5Sclose) < 0) rc = -1;
  return rc;
}

enum { READ_OK = 0, READ_FORMAT = -1, READ_NOMEM = -2 };

/* Read a string attribute holding `*n` strings (scalar or 1-D; fixed-length or
 * variable-length) into a malloc'd array of malloc'd strings. */
static int read_attr_strings(hid_t attr, char ***out, size_t *n) {
  int rc = READ_FORMAT;
  hid_t type = H5I_INVALID_HID, space = H5I_INVALID_HID, mem = H5I_INVALID_HID;
  char **list = NULL;
  size_t count = 0;
  *out = NULL;
  *n = 0;
  if ((type = H5Aget_type(attr)) < 0) goto done;
  if (H5Tget_class(type) != H5T_STRING) goto done;
  if ((space = H5Aget_space(attr)) < 0) goto done;
  int nd = H5Sget_simple_extent_ndims(space);
  if (nd < 0 || nd > 1) goto done;
  hssize_t np = H5Sget_simple_extent_npoints(space);
  if (np < 1 || (size_t)np > MAX_STRING_COUNT) goto done;
  count = (size_t)np;
  list = calloc(count, sizeof *list);
  if (!list) {
    rc = READ_NOMEM;
    goto done;
  }
  htri_t vlen = H5Tis_variable_str(type);
  if (vlen < 0) goto done;
  if (vlen) {
    char **raw = calloc(count, sizeof *raw);
    if (!raw) {
      rc = READ_NOMEM;
      goto done;
    }
    if ((mem = H5Tcopy(H5T_C_S1)) < 0 || H5Tset_size(mem, H5T_VARIABLE) < 0 ||
        H5Aread(attr, mem, raw) < 0) {
      free(raw);
      goto done;
    }
    int nomem = 0;
    for (size_t i = 0; i < count; i++) {
      list[i] = dup_string(raw[i] ? raw[i] : "");
      if (!list[i]) nomem = 1;
    }
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(mem, space, H5P_DEFAULT, raw);
#else
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, raw);
#endif
    free(raw);
    if (nomem) {
      rc = READ_NOMEM;
      goto done;
    }
  } else {
    size_t width = H5Tget_size(type);
    if (width == 0 || width > MAX_STRING_BYTES / count) goto done;
    char *buf = malloc(count * width);
    if (!buf) {
      rc = READ_NOMEM;
      goto done;
    }
    /* memory type = file type: raw bytes, no conversion; terminate ourselves */
    if ((mem = H5Tcopy(type)) < 0 || H5Aread(attr, mem, buf) < 0) {
      free(buf);
      goto done;
    }
    int nomem = 0;
    for (size_t i = 0; i < count && !nomem; i++) {
      const char *s = buf + i * width;
      size_t l = strnlen(s, width);
      list[i] = malloc(l + 1);
      if (!list[i]) {
        nomem = 1;
        break;
      }
      memcpy(list[i], s, l);
      list[i][l] = '\0';
    }
    free(buf);
    if (nomem) {
      rc = READ_NOMEM;
      goto done;
    }
  }
  *out = list;
  *n = count;
  list = NULL;
  rc = READ_OK;
done:
  if (list) ewdls_db_strings_free(list, count);
  close_id(&mem, H5Tclose);
  close_id(&space, H5Sclose);
  close_id(&type, H5Tclose);
  return rc;
}

/* Scalar string attribute `name` of object `obj_path`: READ_OK, READ_FORMAT, READ_NOMEM,
 * or 1 if the attribute does not exist. */
static int read_attr_string_at(hid_t file, const char *obj_path, const char *name,
                               char **value) {
  *value = NULL;
  htri_t e = H5Aexists_by_name(file, obj_path, name, H5P_DEFAULT);
  if (e < 0) return READ_FORMAT;
  if (e == 0) return 1;
  hid_t attr = H5Aopen_by_name(file, obj_path, name, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) return READ_FORMAT;
  char **list = NULL;
  size_t n = 0;
  int rc = read_attr_strings(attr, &list, &n);
  H5Aclose(attr);
  if (rc != READ_OK) return rc;
  if (n != 1) {
    ewdls_db_strings_free(list, n);
    return READ_FORMAT;
  }
  *value = list[0];
  free(list);
  return READ_OK;
}

/* File access properties of the reader: close every object with the file, and
 * (HDF5 >= 1.10.7) take no HDF5 file lock.  Our files are never modified in place (a
 * writer builds a new file and renames it over the old one), so HDF5's locks protect
 * nothing here, and a lock held by another program (e.g. h5py in "r+" mode, or a
 * file system without lock support) would make a reader fail instead of reading the
 * complete file that is there. */
static hid_t file_access_plist(void) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return fapl;
  int ok = H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) >= 0;
#if H5_VERSION_GE(1, 12, 1) || (H5_VERSION_GE(1, 10, 7) && !H5_VERSION_GE(1, 12, 0))
  ok = ok && H5Pset_file_locking(fapl, 0, 1) >= 0;
#endif
  if (!ok) close_id(&fapl, H5Pclose);
  return fapl;
}

/* ---------------------------------------------------------------------- writer */

/* Growth step of the in-memory file image (bytes): 1 MiB, a few steps for a cache,
 * about 12 for the full database (11.5 MB, docs/database.md). */
#define CORE_INCREMENT ((size_t)1 << 20)

/* FNV-1a, 64 bit (Fowler, Noll, Vo): offset basis and prime of the published
 * parameters. */
static uint64_t fnv1a(const void *data, size_t nbytes) {
  const unsigned char *p = data;
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < nbytes; i++) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}

/* Bob Jenkins' lookup3 hashlittle (public domain, 2006), the checksum HDF5 puts on its
 * metadata (H5checksum.c, H5_checksum_lookup3), byte-wise and hence endian-neutral. */
#define ROT32(x, k) (((x) << (k)) | ((x) >> (32 - (k))))
static uint32_t lookup3(const unsigned char *k, size_t length) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (uint32_t)length;
  while (length > 12) {
    a += k[0] + ((uint32_t)k[1] << 8) + ((uint32_t)k[2] << 16) + ((uint32_t)k[3] << 24);
    b += k[4] + ((uint32_t)k[5] << 8) + ((uint32_t)k[6] << 16) + ((uint32_t)k[7] << 24);
    c += k[8] + ((uint32_t)k[9] << 8) + ((uint32_t)k[10] << 16) + ((uint32_t)k[11] << 24);
    a -= c, a ^= ROT32(c, 4), c += b;
    b -= a, b ^= ROT32(a, 6), a += c;
    c -= b, c ^= ROT32(b, 8), b += a;
    a -= c, a ^= ROT32(c, 16), c += b;
    b -= a, b ^= ROT32(a, 19), a += c;
    c -= b, c ^= ROT32(b, 4), b += a;
    length -= 12;
    k += 12;
  }
  if (length == 0) return c;
  uint32_t t[3] = {0, 0, 0};
  for (size_t i = 0; i < length; i++) t[i / 4] += (uint32_t)k[i] << (8 * (i % 4));
  a += t[0], b += t[1], c += t[2];
  c ^= b, c -= ROT32(b, 14);
  a ^= c, a -= ROT32(c, 11);
  b ^= a, b -= ROT32(a, 25);
  c ^= b, c -= ROT32(b, 16);
  a ^= c, a -= ROT32(c, 4);
  b ^= a, b -= ROT32(a, 14);
  c ^= b, c -= ROT32(b, 24);
  return c;
}

/* H5Fget_file_image of HDF5 1.10 clears the "open for writing" status flags in the
 * image's version-2/3 superblock but leaves the old checksum, so the image would not
 * open.  Recompute it: the superblock is signature (8), version, size of offsets A,
 * size of lengths, flags (1 each), four addresses of A bytes, then the lookup3 checksum
 * of those 12 + 4A bytes, little-endian (HDF5 file format specification, "Superblock
 * Format, version 2 and 3").  0 on success, -1 if the image is not such a file. */
static int fix_superblock_checksum(unsigned char *image, size_t size) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (size < 12 || memcmp(image, sig, 8) != 0) return -1;
  if (image[8] < 2) return 0; /* versions 0 and 1 carry no checksum */
  const size_t n = 12 + 4 * (size_t)image[9];
  if (image[9] != 8 || size < n + 4) return -1;
  const uint32_t sum = lookup3(image, n);
  for (int i = 0; i < 4; i++) image[n + (size_t)i] = (unsigned char)(sum >> (8 * i));
  return 0;
}

/* Remember what was written to `path` (n doubles at data). */
static int record_written(ewdls_db_writer *w, const char *path, const double *data, size_t n) {
  if (w->nrec == w->caprec) {
    size_t cap = w->caprec ? 2 * w->caprec : 32;
    written_record *r = realloc(w->rec, cap * sizeof *r);
    if (!r) return -1;
    w->rec = r;
    w->caprec = cap;
  }
  char *p = dup_string(path);
  if (!p) return -1;
  w->rec[w->nrec].path = p;
  w->rec[w->nrec].n = n;
  w->rec[w->nrec].hash = fnv1a(data, n * sizeof *data);
  w->nrec++;
  return 0;
}

/* Compact attribute storage on any object creation property list (group, dataset,
 * file); compact link storage too when is_group. */
static int keep_compact(hid_t ocpl, int is_group) {
  if (H5Pset_obj_track_times(ocpl, 0) < 0) return -1;
  if (H5Pset_attr_phase_change(ocpl, MAX_COMPACT, 0) < 0) return -1;
  if (is_group && H5Pset_link_phase_change(ocpl, MAX_COMPACT, 0) < 0) return -1;
  return 0;
}

static int string_too_long(const char *value) { return strlen(value) > MAX_ATTR_STRING; }

static hid_t group_create_plist(void) {
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl >= 0 && keep_compact(gcpl, 1) < 0) close_id(&gcpl, H5Pclose);
  return gcpl;
}

/* Create every missing group on the way to `path` (the last component too if
 * include_last).  0 on success, -1 on failure (EINVAL-worthy conflicts give -2). */
static int ensure_groups(hid_t file, const char *path, int include_last) {
  char buf[MAX_PATH_LEN];
  size_t len = strlen(path);
  if (len >= sizeof buf) return -2;
  memcpy(buf, path, len + 1);
  hid_t gcpl = group_create_plist();
  if (gcpl < 0) return -1;
  int rc = 0;
  for (size_t i = 1; i <= len && rc == 0; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    if (buf[i] == '\0' && !include_last) break;
    char saved = buf[i];
    buf[i] = '\0';
    H5O_type_t t;
    int e = object_type(file, buf, &t);
    if (e < 0) {
      rc = -1;
    } else if (e == 1) {
      if (t != H5O_TYPE_GROUP) rc = -2;
    } else {
      hid_t g = H5Gcreate2(file, buf, H5P_DEFAULT, gcpl, H5P_DEFAULT);
      if (g < 0 || H5Gclose(g) < 0) rc = -1;
    }
    buf[i] = saved;
  }
  if (H5Pclose(gcpl) < 0 && rc == 0) rc = -1;
  return rc;
}

/* A write that failed for a reason other than a bad argument leaves the file in an
 * unknown state: the writer refuses to commit it. */
static int writer_note(ewdls_db_writer *w, int status) {
  if (w && (status == EWDLS_EIO || status == EWDLS_ENOMEM || status == EWDLS_EFAILED)) w->failed = 1;
  return status;
}

static int writer_usable(const ewdls_db_writer *w) {
  if (!w) return ewdls_status_set(EWDLS_EINVAL, "database writer is NULL");
  if (w->file < 0)
    return ewdls_status_set(EWDLS_EINVAL, "database writer for '%s' is already %s",
                            w->final_path, w->committed ? "committed" : "closed after a failure");
  return EWDLS_SUCCESS;
}

static int writer_alloc_impl(const char *final_path, ewdls_db_writer **out) {
  if (!out) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_writer_alloc: NULL output pointer");
  *out = NULL;
  if (!final_path || !*final_path)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_writer_alloc: empty database path");
  ewdls_db_writer *w = calloc(1, sizeof *w);
  if (!w) return ewdls_status_set(EWDLS_ENOMEM, "out of memory allocating a database writer");
  w->file = H5I_INVALID_HID;
  w->fd = -1;
  char suffix[40];
  snprintf(suffix, sizeof suffix, ".tmp.%ld", (long)getpid());
  w->final_path = dup_string(final_path);
  w->temp_path = concat(final_path, suffix);
  if (!w->final_path || !w->temp_path) {
    ewdls_db_writer_free(w);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory allocating a database writer");
  }
  int s = ewdls_file_check_target(final_path, "database");
  if (s) {
    ewdls_db_writer_free(w);
    return s;
  }
  ewdls_file_ignore_sigxfsz();
  /* The temporary file is created now, so that an unwritable directory is reported
   * before any work is done; it is written at commit. */
  if ((s = ewdls_file_temp_create(w->temp_path, &w->fd))) {
    ewdls_db_writer_free(w);
    return s;
  }
  w->temp_exists = 1;
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE), fapl = H5Pcreate(H5P_FILE_ACCESS);
  int ok = fcpl >= 0 && fapl >= 0 && keep_compact(fcpl, 1) >= 0 &&
           H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) >= 0 &&
           H5Pset_fapl_core(fapl, CORE_INCREMENT, 0) >= 0 &&
           H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) >= 0;
  if (ok) w->file = H5Fcreate(w->temp_path, H5F_ACC_TRUNC, fcpl, fapl);
  if (close_id(&fcpl, H5Pclose) < 0) ok = 0;
  if (close_id(&fapl, H5Pclose) < 0) ok = 0;
  if (!ok || w->file < 0) {
    ewdls_db_writer_free(w);
    return ewdls_status_set(EWDLS_EFAILED, "HDF5 cannot create the in-memory file of database '%s'",
                            final_path);
  }
  int version = EWDLS_DB_SCHEMA_VERSION;
  if (write_attr_scalar(w->file, "schema_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version) < 0) {
    s = ewdls_status_set(EWDLS_EIO, "cannot write schema_version to '%s'", w->temp_path);
    ewdls_db_writer_free(w);
    return s;
  }
  *out = w;
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_alloc(const char *final_path, ewdls_db_writer **w) {
  quiet_state q = quiet_begin();
  int s = writer_alloc_impl(final_path, w);
  quiet_end(q);
  return s;
}

static int set_provenance_impl(ewdls_db_writer *w, const char *program,
                               const char *program_version, const char *git_commit,
                               const char *parameters) {
  int s = writer_usable(w);
  if (s) return s;
  char created[32];
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
    return ewdls_status_set(EWDLS_EFAILED, "cannot format the current UTC time");
  const char *names[5] = {"program", "program_version", "git_commit", "parameters", "created"};
  const char *values[5] = {program, program_version, git_commit, parameters, created};
  for (int i = 0; i < 5; i++)
    if (values[i] && string_too_long(values[i]))
      return ewdls_status_set(EWDLS_EINVAL, "root attribute '%s': %zu bytes, longer than %u",
                              names[i], strlen(values[i]), MAX_ATTR_STRING);
  for (int i = 0; i < 5; i++)
    if (write_attr_string(w->file, names[i], values[i] ? values[i] : "") < 0)
      return ewdls_status_set(EWDLS_EIO, "cannot write root attribute '%s' to '%s'", names[i],
                              w->temp_path);
  w->provenance_set = 1;
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_set_provenance(ewdls_db_writer *w, const char *program,
                                   const char *program_version, const char *git_commit,
                                   const char *parameters) {
  quiet_state q = quiet_begin();
  int s = set_provenance_impl(w, program, program_version, git_commit, parameters);
  quiet_end(q);
  return writer_note(w, s);
}

static int add_group_impl(ewdls_db_writer *w, const char *path, const char *description) {
  int s = writer_usable(w);
  if (s) return s;
  if (!valid_path(path, 1))
    return ewdls_status_set(EWDLS_EINVAL, "invalid group path '%s'", path ? path : "(null)");
  if (description && string_too_long(description))
    return ewdls_status_set(EWDLS_EINVAL, "group '%s': description longer than %u bytes", path,
                            MAX_ATTR_STRING);
  int e = ensure_groups(w->file, path, 1);
  if (e == -2)
    return ewdls_status_set(EWDLS_EINVAL, "cannot create group '%s': a dataset is in the way",
                            path);
  if (e < 0) return ewdls_status_set(EWDLS_EIO, "cannot create group '%s' in '%s'", path,
                                     w->temp_path);
  if (description) {
    hid_t g = H5Gopen2(w->file, path, H5P_DEFAULT);
    int bad = g < 0 || write_attr_string(g, "description", description) < 0;
    if (close_id(&g, H5Gclose) < 0) bad = 1;
    if (bad)
      return ewdls_status_set(EWDLS_EIO, "cannot write description of group '%s'", path);
  }
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_add_group(ewdls_db_writer *w, const char *path, const char *description) {
  quiet_state q = quiet_begin();
  int s = add_group_impl(w, path, description);
  quiet_end(q);
  return writer_note(w, s);
}

/* Chunk shape: the layout's (0 = the whole dimension, clipped to the dimension); without
 * a layout the whole dataset if it has <= CHUNK_ELEMENTS elements, otherwise repeatedly
 * halve the longest chunk dimension. */
static void choose_chunk(int rank, const hsize_t *dims, const ewdls_db_layout *layout, hsize_t *chunk) {
  for (int i = 0; i < rank; i++) chunk[i] = dims[i];
  if (layout) {
    for (int i = 0; i < rank; i++)
      if (layout->chunk[i] > 0 && layout->chunk[i] < dims[i]) chunk[i] = layout->chunk[i];
    return;
  }
  for (;;) {
    hsize_t n = 1;
    int longest = 0;
    for (int i = 0; i < rank; i++) {
      n *= chunk[i];
      if (chunk[i] > chunk[longest]) longest = i;
    }
    if (n <= CHUNK_ELEMENTS || chunk[longest] <= 1) return;
    chunk[longest] = (chunk[longest] + 1) / 2;
  }
}

/* Write one filtered double dataset with its attributes.  axes may be NULL (axis
 * datasets).  Returns 0 or -1; on failure nothing is left behind under `path`. */
static int write_dataset(hid_t file, const char *path, int rank, const hsize_t *dims,
                         const double *data, const char *kind, const char *units,
                         const char *description, const char *const *axes,
                         const ewdls_db_layout *layout, int compress) {
  int rc = -1, created = 0;
  hid_t space = H5I_INVALID_HID, dcpl = H5I_INVALID_HID, ds = H5I_INVALID_HID;
  hsize_t chunk[EWDLS_DB_MAX_RANK];
  choose_chunk(rank, dims, layout, chunk);
  if ((space = H5Screate_simple(rank, dims, NULL)) < 0) goto done;
  if ((dcpl = H5Pcreate(H5P_DATASET_CREATE)) < 0) goto done;
  if (H5Pset_chunk(dcpl, rank, chunk) < 0) goto done;
  /* write pipeline order: shuffle, deflate, then the checksum of the compressed bytes,
   * so that on read the checksum is verified before anything is decompressed */
  if (compress && H5Pset_shuffle(dcpl) < 0) goto done;
  if (compress && H5Pset_deflate(dcpl, DEFLATE_LEVEL) < 0) goto done;
  if (H5Pset_fletcher32(dcpl) < 0) goto done;
  if (keep_compact(dcpl, 0) < 0) goto done;
  if ((ds = H5Dcreate2(file, path, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)) < 0)
    goto done;
  created = 1;
  if (H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) goto done;
  if (write_attr_string(ds, "kind", kind) < 0) goto done;
  if (write_attr_string(ds, "units", units) < 0) goto done;
  if (write_attr_string(ds, "description", description) < 0) goto done;
  if (axes && write_attr_string_array(ds, "axes", (size_t)rank, axes) < 0) goto done;
  rc = 0;
done:
  /* H5Dclose may flush the dataset's chunk cache: its failure is a failed write */
  if (close_id(&ds, H5Dclose) < 0) rc = -1;
  if (close_id(&dcpl, H5Pclose) < 0) rc = -1;
  if (close_id(&space, H5Sclose) < 0) rc = -1;
  if (rc < 0 && created) H5Ldelete(file, path, H5P_DEFAULT);
  return rc;
}

static int check_new_dataset(ewdls_db_writer *w, const char *what, const char *path,
                             const char *units, const char *description) {
  if (!valid_path(path, 0))
    return ewdls_status_set(EWDLS_EINVAL, "invalid %s path '%s'", what, path ? path : "(null)");
  if (has_err_suffix(path))
    return ewdls_status_set(EWDLS_EINVAL,
                            "%s path '%s': names ending in \"_err\" are reserved for error datasets",
                            what, path);
  if (!units || !*units)
    return ewdls_status_set(EWDLS_EINVAL, "%s '%s': units missing (use \"1\" if dimensionless)",
                            what, path);
  if (!description || !*description)
    return ewdls_status_set(EWDLS_EINVAL, "%s '%s': description missing", what, path);
  if (string_too_long(units) || string_too_long(description))
    return ewdls_status_set(EWDLS_EINVAL, "%s '%s': units or description longer than %u bytes",
                            what, path, MAX_ATTR_STRING);
  int e = object_type(w->file, path, NULL);
  if (e < 0) return ewdls_status_set(EWDLS_EIO, "cannot look up '%s' in '%s'", path, w->temp_path);
  if (e > 0) return ewdls_status_set(EWDLS_EINVAL, "'%s' already exists in the database", path);
  e = ensure_groups(w->file, path, 0);
  if (e == -2)
    return ewdls_status_set(EWDLS_EINVAL, "cannot create '%s': a parent is not a group", path);
  if (e < 0)
    return ewdls_status_set(EWDLS_EIO, "cannot create the groups of '%s' in '%s'", path,
                            w->temp_path);
  return EWDLS_SUCCESS;
}

static int put_axis_impl(ewdls_db_writer *w, const char *path, size_t n, const double *values,
                         const char *units, const char *description) {
  int s = writer_usable(w);
  if (s) return s;
  if (n < 1 || !values)
    return ewdls_status_set(EWDLS_EINVAL, "axis '%s': needs n >= 1 values", path ? path : "(null)");
  for (size_t i = 0; i < n; i++)
    if (!isfinite(values[i]))
      return ewdls_status_set(EWDLS_EINVAL, "axis '%s': value %zu is not finite", path, i);
  if (n > 1) {
    int up = values[1] > values[0];
    for (size_t i = 1; i < n; i++)
      if (up ? !(values[i] > values[i - 1]) : !(values[i] < values[i - 1]))
        return ewdls_status_set(EWDLS_EINVAL, "axis '%s': values not strictly monotonic at %zu",
                                path, i);
  }
  if ((s = check_new_dataset(w, "axis", path, units, description))) return s;
  hsize_t dim = n;
  if (write_dataset(w->file, path, 1, &dim, values, "axis", units, description, NULL, NULL, 1) < 0)
    return ewdls_status_set(EWDLS_EIO, "cannot write axis '%s' to '%s'", path, w->temp_path);
  if (record_written(w, path, values, n) < 0)
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory recording axis '%s'", path);
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_put_axis(ewdls_db_writer *w, const char *path, size_t n,
                             const double *values, const char *units,
                             const char *description) {
  quiet_state q = quiet_begin();
  int s = put_axis_impl(w, path, n, values, units, description);
  quiet_end(q);
  return writer_note(w, s);
}

/* Is `axis` an axis dataset of this writer with `len` points? */
static int check_axis(ewdls_db_writer *w, const char *data_path, int dim, const char *axis,
                      size_t len) {
  if (!valid_path(axis, 0))
    return ewdls_status_set(EWDLS_EINVAL, "'%s': invalid axis path for dimension %d", data_path,
                            dim);
  H5O_type_t t;
  int e = object_type(w->file, axis, &t);
  if (e < 0) return ewdls_status_set(EWDLS_EIO, "cannot look up axis '%s'", axis);
  if (e == 0 || t != H5O_TYPE_DATASET)
    return ewdls_status_set(EWDLS_EINVAL, "'%s': axis '%s' of dimension %d has not been written",
                            data_path, axis, dim);
  char *kind = NULL;
  int r = read_attr_string_at(w->file, axis, "kind", &kind);
  int is_axis = r == READ_OK && strcmp(kind, "axis") == 0;
  free(kind);
  if (!is_axis)
    return ewdls_status_set(EWDLS_EINVAL, "'%s': '%s' (dimension %d) is not an axis dataset",
                            data_path, axis, dim);
  hid_t ds = H5Dopen2(w->file, axis, H5P_DEFAULT);
  hid_t sp = ds >= 0 ? H5Dget_space(ds) : H5I_INVALID_HID;
  hsize_t n = 0;
  int nd = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  if (nd == 1) H5Sget_simple_extent_dims(sp, &n, NULL);
  close_id(&sp, H5Sclose);
  close_id(&ds, H5Dclose);
  if (nd != 1) return ewdls_status_set(EWDLS_EIO, "cannot read the shape of axis '%s'", axis);
  if (n != len)
    return ewdls_status_set(EWDLS_EINVAL,
                            "'%s': dimension %d has length %zu but axis '%s' has %llu points",
                            data_path, dim, len, axis, (unsigned long long)n);
  return EWDLS_SUCCESS;
}

static int put_impl(ewdls_db_writer *w, const char *path, int rank, const size_t *dims,
                    const char *const *axes, const double *data, const double *err,
                    const char *units, const char *description, const ewdls_db_layout *layout) {
  int s = writer_usable(w);
  if (s) return s;
  const char *p = path ? path : "(null)";
  if (rank < 1 || rank > EWDLS_DB_MAX_RANK)
    return ewdls_status_set(EWDLS_EINVAL, "dataset '%s': rank %d outside 1..%d", p, rank,
                            EWDLS_DB_MAX_RANK);
  if (!dims || !data || !axes)
    return ewdls_status_set(EWDLS_EINVAL, "dataset '%s': dims, axes and data are required", p);
  size_t nelem = 1;
  hsize_t hdims[EWDLS_DB_MAX_RANK];
  for (int i = 0; i < rank; i++) {
    if (dims[i] < 1)
      return ewdls_status_set(EWDLS_EINVAL, "dataset '%s': dimension %d is empty", p, i);
    if (nelem > SIZE_MAX / sizeof(double) / dims[i])
      return ewdls_status_set(EWDLS_EINVAL, "dataset '%s': too many elements", p);
    nelem *= dims[i];
    hdims[i] = dims[i];
  }
  if (err)
    for (size_t i = 0; i < nelem; i++)
      if (err[i] < 0)
        return ewdls_status_set(EWDLS_EINVAL, "dataset '%s': error estimate %zu is negative (%g)",
                                p, i, err[i]);
  if ((s = check_new_dataset(w, "dataset", path, units, description))) return s;
  for (int i = 0; i < rank; i++)
    if ((s = check_axis(w, path, i, axes[i], dims[i]))) return s;
  char *err_path = concat(path, "_err");
  if (!err_path) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  if (err) {
    int e = object_type(w->file, err_path, NULL);
    if (e != 0) {
      free(err_path);
      return ewdls_status_set(EWDLS_EINVAL, "'%s_err' already exists in the database", path);
    }
  }
  if (write_dataset(w->file, path, rank, hdims, data, "data", units, description, axes, layout,
                    !layout || layout->compress_data) < 0) {
    free(err_path);
    return ewdls_status_set(EWDLS_EIO, "cannot write dataset '%s' to '%s'", path, w->temp_path);
  }
  if (err) {
    char *err_desc = concat("absolute error estimate of ", path);
    int bad = !err_desc || write_dataset(w->file, err_path, rank, hdims, err, "error", units,
                                         err_desc, axes, layout, !layout || layout->compress_err) < 0;
    free(err_desc);
    if (bad) {
      H5Ldelete(w->file, path, H5P_DEFAULT);
      free(err_path);
      return ewdls_status_set(EWDLS_EIO, "cannot write error dataset '%s_err' to '%s'", path,
                              w->temp_path);
    }
  }
  const int nomem = record_written(w, path, data, nelem) < 0 || (err && record_written(w, err_path, err, nelem) < 0);
  free(err_path);
  if (nomem) return ewdls_status_set(EWDLS_ENOMEM, "out of memory recording dataset '%s'", path);
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_put(ewdls_db_writer *w, const char *path, int rank, const size_t *dims,
                        const char *const *axes, const double *data, const double *err,
                        const char *units, const char *description) {
  return ewdls_db_writer_put_layout(w, path, rank, dims, axes, data, err, units, description, NULL);
}

int ewdls_db_writer_put_layout(ewdls_db_writer *w, const char *path, int rank, const size_t *dims,
                               const char *const *axes, const double *data, const double *err,
                               const char *units, const char *description,
                               const ewdls_db_layout *layout) {
  quiet_state q = quiet_begin();
  int s = put_impl(w, path, rank, dims, axes, data, err, units, description, layout);
  quiet_end(q);
  return writer_note(w, s);
}

/* Shared by the two attribute setters: kind 's' (string) or 'd' (double). */
static int set_attr_impl(ewdls_db_writer *w, const char *obj_path, const char *name, char kind,
                         const char *svalue, double dvalue) {
  int s = writer_usable(w);
  if (s) return s;
  if (!valid_path(obj_path, 1))
    return ewdls_status_set(EWDLS_EINVAL, "invalid object path '%s'", obj_path ? obj_path : "(null)");
  if (!name || !*name)
    return ewdls_status_set(EWDLS_EINVAL, "empty attribute name on '%s'", obj_path);
  if (strcmp(name, "schema_version") == 0)
    return ewdls_status_set(EWDLS_EINVAL, "attribute 'schema_version' is reserved");
  if (kind == 's' && !svalue)
    return ewdls_status_set(EWDLS_EINVAL, "attribute '%s' on '%s': NULL value", name, obj_path);
  if (kind == 's' && string_too_long(svalue))
    return ewdls_status_set(EWDLS_EINVAL, "attribute '%s' on '%s': %zu bytes, longer than %u",
                            name, obj_path, strlen(svalue), MAX_ATTR_STRING);
  if (strlen(name) > 255)
    return ewdls_status_set(EWDLS_EINVAL, "attribute name on '%s' longer than 255 bytes", obj_path);
  int e = object_type(w->file, obj_path, NULL);
  if (e < 0) return ewdls_status_set(EWDLS_EIO, "cannot look up '%s'", obj_path);
  if (e == 0) return ewdls_status_set(EWDLS_EINVAL, "no object '%s' to set attribute '%s' on",
                                      obj_path, name);
  hid_t obj = H5Oopen(w->file, obj_path, H5P_DEFAULT);
  int bad = obj < 0;
  if (!bad) {
    if (kind == 's')
      bad = write_attr_string(obj, name, svalue) < 0;
    else
      bad = write_attr_scalar(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &dvalue) < 0;
    if (H5Oclose(obj) < 0) bad = 1;
  }
  if (bad)
    return ewdls_status_set(EWDLS_EIO, "cannot write attribute '%s' on '%s'", name, obj_path);
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_set_attr_string(ewdls_db_writer *w, const char *obj_path,
                                    const char *name, const char *value) {
  quiet_state q = quiet_begin();
  int s = set_attr_impl(w, obj_path, name, 's', value, 0.0);
  quiet_end(q);
  return writer_note(w, s);
}

int ewdls_db_writer_set_attr_double(ewdls_db_writer *w, const char *obj_path,
                                    const char *name, double value) {
  quiet_state q = quiet_begin();
  int s = set_attr_impl(w, obj_path, name, 'd', NULL, value);
  quiet_end(q);
  return writer_note(w, s);
}

/* A failed commit: the temporary file is removed, the final file untouched. */
static int commit_fail(ewdls_db_writer *w, int status) {
  char m[1024];
  snprintf(m, sizeof m, "%s", ewdls_status_message());
  if (w->fd >= 0) close(w->fd);
  w->fd = -1;
  if (w->temp_exists) unlink(w->temp_path);
  w->temp_exists = 0;
  return ewdls_status_set(status, "cannot commit database '%s' (previous file kept): %s", w->final_path, m);
}

/* Read every dataset the writer recorded back from the temporary file and compare its
 * values (count and hash) with what was written. */
static int verify_written(const ewdls_db_writer *w) {
  ewdls_db *db = NULL;
  int s = ewdls_db_open(w->temp_path, &db);
  for (size_t i = 0; !s && i < w->nrec; i++) {
    double *v = NULL;
    size_t dims[EWDLS_DB_MAX_RANK];
    int rank;
    if ((s = ewdls_db_read(db, w->rec[i].path, &v, dims, &rank))) break;
    size_t n = 1;
    for (int r = 0; r < rank; r++) n *= dims[r];
    if (n != w->rec[i].n || fnv1a(v, n * sizeof *v) != w->rec[i].hash)
      s = ewdls_status_set(EWDLS_EIO, "'%s' read back from '%s' differs from what was written",
                           w->rec[i].path, w->temp_path);
    free(v);
  }
  ewdls_db_close(db);
  return s;
}

static int commit_impl(ewdls_db_writer *w) {
  int s = writer_usable(w);
  if (s) return s;
  if (!w->provenance_set)
    return ewdls_status_set(EWDLS_EINVAL,
                            "database '%s': provenance not set (ewdls_db_writer_set_provenance)",
                            w->final_path);
  if (w->failed) {
    ewdls_status_set(EWDLS_EIO, "an earlier write to the database failed");
    close_id(&w->file, H5Fclose);
    return commit_fail(w, EWDLS_EIO);
  }
  /* 1. the complete file image, from memory */
  unsigned char *image = NULL;
  ssize_t size = -1;
  if (H5Fflush(w->file, H5F_SCOPE_GLOBAL) >= 0) size = H5Fget_file_image(w->file, NULL, 0);
  if (size > 0 && (image = malloc((size_t)size)) != NULL &&
      (H5Fget_file_image(w->file, image, (size_t)size) != size ||
       fix_superblock_checksum(image, (size_t)size) < 0)) {
    free(image);
    image = NULL;
  }
  const int closed = close_id(&w->file, H5Fclose);
  if (!image || closed < 0) {
    free(image);
    ewdls_status_set(EWDLS_EFAILED, "HDF5 could not produce the file image%s",
                     size > 0 && !image ? " (out of memory)" : "");
    return commit_fail(w, EWDLS_EFAILED);
  }
  /* 2. written, fsynced, closed and read back byte for byte (ewdls_file.h) */
  const int fd = w->fd;
  w->fd = -1;
  s = ewdls_file_write_all(fd, w->temp_path, image, (size_t)size);
  free(image);
  if (s) return commit_fail(w, EWDLS_EIO);
  /* 3. re-opened as a database and every dataset compared with what was put */
  if ((s = verify_written(w))) return commit_fail(w, EWDLS_EIO);
  /* 4. renamed over the final name */
  if ((s = ewdls_file_replace(w->temp_path, w->final_path))) return commit_fail(w, EWDLS_EIO);
  w->temp_exists = 0;
  w->committed = 1;
  return EWDLS_SUCCESS;
}

int ewdls_db_writer_commit(ewdls_db_writer *w) {
  quiet_state q = quiet_begin();
  int s = commit_impl(w);
  quiet_end(q);
  return s;
}

void ewdls_db_writer_free(ewdls_db_writer *w) {
  if (!w) return;
  quiet_state q = quiet_begin();
  if (w->file >= 0) H5Fclose(w->file);
  quiet_end(q);
  if (w->fd >= 0) close(w->fd);
  if (w->temp_exists && w->temp_path) unlink(w->temp_path);
  for (size_t i = 0; i < w->nrec; i++) free(w->rec[i].path);
  free(w->rec);
  free(w->final_path);
  free(w->temp_path);
  free(w);
}

const char *ewdls_db_writer_temp_path(const ewdls_db_writer *w) { return w ? w->temp_path : NULL; }

/* ---------------------------------------------------------------------- reader */

static int open_impl(const char *path, ewdls_db **out) {
  if (!out) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_open: NULL output pointer");
  *out = NULL;
  if (!path || !*path) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_open: empty path");
  struct stat st;
  if (stat(path, &st) != 0)
    return ewdls_status_set(EWDLS_EIO, "cannot open database '%s': %s", path, strerror(errno));
  if (S_ISDIR(st.st_mode))
    return ewdls_status_set(EWDLS_EIO, "cannot open database '%s': is a directory", path);
  /* a FIFO would block the open (and HDF5's reads) forever; devices and sockets are no
   * databases either */
  if (!S_ISREG(st.st_mode))
    return ewdls_status_set(EWDLS_EIO, "cannot open database '%s': not a regular file", path);
  int fd = open(path, O_RDONLY | O_NONBLOCK);
  if (fd < 0)
    return ewdls_status_set(EWDLS_EIO, "cannot open database '%s': %s", path, strerror(errno));
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    return ewdls_status_set(EWDLS_EIO, "cannot open database '%s': not a regular file", path);
  }
  close(fd);
  if (H5Fis_hdf5(path) <= 0)
    return ewdls_status_set(EWDLS_EFORMAT, "cannot open database '%s': not an HDF5 file", path);
  ewdls_db *db = calloc(1, sizeof *db);
  if (!db || !(db->path = dup_string(path))) {
    free(db);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory opening database '%s'", path);
  }
  hid_t fapl = file_access_plist();
  if (fapl < 0) {
    free(db->path);
    free(db);
    return ewdls_status_set(EWDLS_EFAILED, "HDF5 property setup failed opening '%s'", path);
  }
  db->file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (db->file < 0) {
    free(db->path);
    free(db);
    return ewdls_status_set(EWDLS_EFORMAT,
                            "cannot open database '%s': corrupted or truncated HDF5 file", path);
  }
  /* schema_version: an integer scalar */
  int status = EWDLS_SUCCESS;
  hid_t attr = H5I_INVALID_HID, type = H5I_INVALID_HID, space = H5I_INVALID_HID;
  htri_t e = H5Aexists(db->file, "schema_version");
  if (e < 0) {
    status = ewdls_status_set(EWDLS_EFORMAT, "database '%s': corrupted root group", path);
  } else if (e == 0) {
    status = ewdls_status_set(EWDLS_EFORMAT,
                              "'%s' is not an ewdls database (no root attribute schema_version)",
                              path);
  } else {
    long long version = 0;
    attr = H5Aopen(db->file, "schema_version", H5P_DEFAULT);
    if (attr >= 0) type = H5Aget_type(attr);
    if (attr >= 0) space = H5Aget_space(attr);
    if (attr < 0 || type < 0 || space < 0 || H5Tget_class(type) != H5T_INTEGER ||
        H5Sget_simple_extent_npoints(space) != 1 ||
        H5Aread(attr, H5T_NATIVE_LLONG, &version) < 0)
      status = ewdls_status_set(EWDLS_EFORMAT,
                                "database '%s': schema_version is not a readable integer", path);
    else if (version != EWDLS_DB_SCHEMA_VERSION)
      status = ewdls_status_set(EWDLS_EFORMAT,
                                "database '%s' has schema version %lld, but this program reads "
                                "schema version %d",
                                path, version, EWDLS_DB_SCHEMA_VERSION);
  }
  close_id(&space, H5Sclose);
  close_id(&type, H5Tclose);
  close_id(&attr, H5Aclose);
  if (status) {
    H5Fclose(db->file);
    free(db->path);
    free(db);
    return status;
  }
  *out = db;
  return EWDLS_SUCCESS;
}

int ewdls_db_open(const char *path, ewdls_db **db) {
  quiet_state q = quiet_begin();
  int s = open_impl(path, db);
  quiet_end(q);
  return s;
}

void ewdls_db_close(ewdls_db *db) {
  if (!db) return;
  quiet_state q = quiet_begin();
  if (db->file >= 0) H5Fclose(db->file);
  quiet_end(q);
  free(db->path);
  free(db);
}

int ewdls_db_has(const ewdls_db *db, const char *path) {
  if (!db || !valid_path(path, 1)) return 0;
  quiet_state q = quiet_begin();
  int e = object_type(db->file, path, NULL);
  quiet_end(q);
  return e == 1;
}

/* Look up `path` as a dataset: EWDLS_SUCCESS, or a status with a message. */
static int find_dataset(const ewdls_db *db, const char *path) {
  if (!valid_path(path, 0))
    return ewdls_status_set(EWDLS_EINVAL, "invalid dataset path '%s'", path ? path : "(null)");
  H5O_type_t t;
  int e = object_type(db->file, path, &t);
  if (e < 0)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot look up '%s' (corrupted file)",
                            db->path, path);
  if (e == 0) return ewdls_status_set(EWDLS_EINVAL, "no dataset '%s' in database '%s'", path,
                                      db->path);
  if (t != H5O_TYPE_DATASET)
    return ewdls_status_set(EWDLS_EINVAL, "'%s' in database '%s' is not a dataset", path, db->path);
  return EWDLS_SUCCESS;
}

/* Open dataset and get its shape; on success *ds is open. */
static int open_dataset_shape_dapl(const ewdls_db *db, const char *path, hid_t dapl, hid_t *ds,
                                   size_t dims[EWDLS_DB_MAX_RANK], int *rank, size_t *nelem) {
  int s = find_dataset(db, path);
  if (s) return s;
  hid_t d = H5Dopen2(db->file, path, dapl);
  if (d < 0)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot open dataset '%s' (corrupted file)",
                            db->path, path);
  hid_t sp = H5Dget_space(d);
  int nd = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  hsize_t h[EWDLS_DB_MAX_RANK] = {0};
  if (nd >= 1 && nd <= EWDLS_DB_MAX_RANK && H5Sget_simple_extent_dims(sp, h, NULL) < 0) nd = -1;
  if (sp >= 0) H5Sclose(sp);
  if (nd < 1 || nd > EWDLS_DB_MAX_RANK) {
    H5Dclose(d);
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': dataset '%s' has rank %d (want 1..%d)",
                            db->path, path, nd, EWDLS_DB_MAX_RANK);
  }
  size_t n = 1;
  for (int i = 0; i < EWDLS_DB_MAX_RANK; i++) dims[i] = 0;
  for (int i = 0; i < nd; i++) {
    if (h[i] < 1 || h[i] > SIZE_MAX || n > SIZE_MAX / sizeof(double) / (size_t)h[i]) {
      H5Dclose(d);
      return ewdls_status_set(EWDLS_EFORMAT, "database '%s': dataset '%s' has an invalid shape",
                              db->path, path);
    }
    n *= (size_t)h[i];
    dims[i] = (size_t)h[i];
  }
  *ds = d;
  *rank = nd;
  if (nelem) *nelem = n;
  return EWDLS_SUCCESS;
}

static int open_dataset_shape(const ewdls_db *db, const char *path, hid_t *ds,
                              size_t dims[EWDLS_DB_MAX_RANK], int *rank, size_t *nelem) {
  return open_dataset_shape_dapl(db, path, H5P_DEFAULT, ds, dims, rank, nelem);
}

static int shape_impl(const ewdls_db *db, const char *path, size_t dims[EWDLS_DB_MAX_RANK],
                      int *rank) {
  if (!db || !dims || !rank) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_shape: NULL argument");
  hid_t ds;
  int s = open_dataset_shape(db, path, &ds, dims, rank, NULL);
  if (s) return s;
  H5Dclose(ds);
  return EWDLS_SUCCESS;
}

int ewdls_db_shape(const ewdls_db *db, const char *path, size_t dims[EWDLS_DB_MAX_RANK],
                   int *rank) {
  quiet_state q = quiet_begin();
  int s = shape_impl(db, path, dims, rank);
  quiet_end(q);
  return s;
}

static int storage_impl(const ewdls_db *db, const char *path, ewdls_db_storage *out) {
  if (!db || !out) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_storage: NULL argument");
  memset(out, 0, sizeof *out);
  hid_t ds;
  size_t dims[EWDLS_DB_MAX_RANK];
  int rank;
  int s = open_dataset_shape(db, path, &ds, dims, &rank, NULL);
  if (s) return s;
  hid_t dcpl = H5Dget_create_plist(ds);
  int ok = dcpl >= 0;
  if (ok && H5Pget_layout(dcpl) == H5D_CHUNKED) {
    hsize_t c[EWDLS_DB_MAX_RANK] = {0};
    ok = H5Pget_chunk(dcpl, rank, c) == rank;
    for (int i = 0; ok && i < rank; i++) out->chunk[i] = (size_t)c[i];
  }
  const int nf = ok ? H5Pget_nfilters(dcpl) : -1;
  ok = ok && nf >= 0;
  for (int f = 0; ok && f < nf; f++) {
    unsigned flags, cd[8];
    size_t ncd = 8;
    char name[64];
    const H5Z_filter_t id = H5Pget_filter2(dcpl, (unsigned)f, &flags, &ncd, cd, sizeof name, name, NULL);
    if (id == H5Z_FILTER_DEFLATE) out->deflate = 1;
    else if (id == H5Z_FILTER_SHUFFLE) out->shuffle = 1;
    else if (id == H5Z_FILTER_FLETCHER32) out->fletcher32 = 1;
    else if (id < 0) ok = 0;
  }
  if (dcpl >= 0) H5Pclose(dcpl);
  H5Dclose(ds);
  if (!ok)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot read the storage layout of '%s'", db->path, path);
  out->rank = rank;
  return EWDLS_SUCCESS;
}

int ewdls_db_storage_of(const ewdls_db *db, const char *path, ewdls_db_storage *out) {
  quiet_state q = quiet_begin();
  int s = storage_impl(db, path, out);
  quiet_end(q);
  return s;
}

static int read_impl(const ewdls_db *db, const char *path, double **data,
                     size_t dims[EWDLS_DB_MAX_RANK], int *rank) {
  if (!db || !data || !dims || !rank)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_read: NULL argument");
  *data = NULL;
  hid_t ds;
  size_t d[EWDLS_DB_MAX_RANK], nelem;
  int r;
  int s = open_dataset_shape(db, path, &ds, d, &r, &nelem);
  if (s) return s;
  hid_t type = H5Dget_type(ds);
  H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  if (type >= 0) H5Tclose(type);
  if (cls != H5T_FLOAT) {
    H5Dclose(ds);
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': dataset '%s' is not a floating-point dataset", db->path,
                            path);
  }
  double *buf = malloc(nelem * sizeof *buf);
  if (!buf) {
    H5Dclose(ds);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory reading '%s' (%zu values)", path, nelem);
  }
  herr_t rc = H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  H5Dclose(ds);
  if (rc < 0) {
    free(buf);
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': cannot read dataset '%s' (checksum or decompression "
                            "failure: the file is corrupted)",
                            db->path, path);
  }
  *data = buf;
  *rank = r;
  for (int i = 0; i < EWDLS_DB_MAX_RANK; i++) dims[i] = d[i];
  return EWDLS_SUCCESS;
}

int ewdls_db_read(const ewdls_db *db, const char *path, double **data,
                  size_t dims[EWDLS_DB_MAX_RANK], int *rank) {
  quiet_state q = quiet_begin();
  int s = read_impl(db, path, data, dims, rank);
  quiet_end(q);
  return s;
}

/* A second file id on the already open file (H5Freopen shares the open file, not the
 * path): it stays valid after db is closed (H5F_CLOSE_STRONG closes only the objects
 * opened through the closed id), and a path replaced in the meantime does not matter. */
static int reopen_impl(const ewdls_db *db, ewdls_db **out) {
  if (!db || !out) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_reopen: NULL argument");
  *out = NULL;
  ewdls_db *r = calloc(1, sizeof *r);
  if (!r || !(r->path = dup_string(db->path))) {
    free(r);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory reopening database '%s'", db->path);
  }
  if ((r->file = H5Freopen(db->file)) < 0) {
    free(r->path);
    free(r);
    return ewdls_status_set(EWDLS_EFORMAT, "cannot reopen database '%s'", db->path);
  }
  *out = r;
  return EWDLS_SUCCESS;
}

int ewdls_db_reopen(const ewdls_db *db, ewdls_db **out) {
  quiet_state q = quiet_begin();
  int s = reopen_impl(db, out);
  quiet_end(q);
  return s;
}

/* Rows [first, first + count) of dimension 0 as a hyperslab: HDF5 reads (and checks)
 * only the chunks that hold them. */
static int read_rows_impl(const ewdls_db *db, const char *path, size_t first, size_t count, double *buf) {
  if (!db || !buf) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_read_rows: NULL argument");
  hid_t ds;
  size_t d[EWDLS_DB_MAX_RANK];
  int r;
  /* No chunk cache: every chunk of the rows is read (and its checksum checked) once and
   * copied to buf, and the caller keeps buf; cached chunks would only be memory touched
   * (page faults) and freed at H5Dclose (docs/query.md "Cost"). */
  hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  if (dapl < 0 || H5Pset_chunk_cache(dapl, 0, 0, 1.0) < 0) {
    if (dapl >= 0) H5Pclose(dapl);
    return ewdls_status_set(EWDLS_ENOMEM, "database '%s': cannot set up reading '%s'", db->path, path);
  }
  int s = open_dataset_shape_dapl(db, path, dapl, &ds, d, &r, NULL);
  H5Pclose(dapl);
  if (s) return s;
  hid_t type = H5Dget_type(ds);
  H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  if (type >= 0) H5Tclose(type);
  if (cls != H5T_FLOAT || count < 1 || first > d[0] || count > d[0] - first) {
    H5Dclose(ds);
    return cls != H5T_FLOAT
               ? ewdls_status_set(EWDLS_EFORMAT, "database '%s': dataset '%s' is not a floating-point dataset",
                                  db->path, path)
               : ewdls_status_set(EWDLS_EINVAL, "database '%s': rows %zu..%zu outside '%s' (%zu rows)", db->path,
                                  first, first + count, path, d[0]);
  }
  /* the stored chunks themselves where the layout allows (db_rows.h: the same doubles, the
   * same checksums, a third of the time); otherwise, or on any mismatch, through H5Dread */
  const int direct = db_rows_direct(ds, d, r, first, count, buf);
  if (direct != 0) {
    H5Dclose(ds);
    return direct > 0 ? EWDLS_SUCCESS : ewdls_status_set(EWDLS_ENOMEM, "out of memory reading '%s'", path);
  }
  H5Eclear2(H5E_DEFAULT);
  hsize_t start[EWDLS_DB_MAX_RANK] = {0}, cnt[EWDLS_DB_MAX_RANK] = {0};
  for (int i = 0; i < r; i++) cnt[i] = (hsize_t)d[i];
  start[0] = (hsize_t)first, cnt[0] = (hsize_t)count;
  hid_t fs = H5Dget_space(ds), ms = H5Screate_simple(r, cnt, NULL);
  herr_t rc = fs >= 0 && ms >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) : -1;
  if (rc >= 0) rc = H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, buf);
  if (ms >= 0) H5Sclose(ms);
  if (fs >= 0) H5Sclose(fs);
  H5Dclose(ds);
  if (rc < 0)
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': cannot read rows of dataset '%s' (checksum or decompression "
                            "failure: the file is corrupted)",
                            db->path, path);
  return EWDLS_SUCCESS;
}

int ewdls_db_read_rows(const ewdls_db *db, const char *path, size_t first, size_t count, double *buf) {
  quiet_state q = quiet_begin();
  int s = read_rows_impl(db, path, first, count, buf);
  quiet_end(q);
  return s;
}

int ewdls_db_read_err(const ewdls_db *db, const char *path, double **err,
                      size_t dims[EWDLS_DB_MAX_RANK], int *rank) {
  if (err) *err = NULL;
  if (!db || !err || !dims || !rank)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_read_err: NULL argument");
  if (!valid_path(path, 0))
    return ewdls_status_set(EWDLS_EINVAL, "invalid dataset path '%s'", path ? path : "(null)");
  char *ep = concat(path, "_err");
  if (!ep) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  int s;
  if (!ewdls_db_has(db, ep))
    s = ewdls_status_set(EWDLS_EINVAL, "dataset '%s' in database '%s' has no error dataset", path,
                         db->path);
  else
    s = ewdls_db_read(db, ep, err, dims, rank);
  free(ep);
  return s;
}

static int axes_impl(const ewdls_db *db, const char *path, char ***axes, size_t *n) {
  if (!db || !axes || !n) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_axes: NULL argument");
  *axes = NULL;
  *n = 0;
  int s = find_dataset(db, path);
  if (s) return s;
  htri_t e = H5Aexists_by_name(db->file, path, "axes", H5P_DEFAULT);
  if (e < 0)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot read attributes of '%s'",
                            db->path, path);
  if (e == 0)
    return ewdls_status_set(EWDLS_EINVAL, "dataset '%s' in database '%s' has no axes", path,
                            db->path);
  hid_t attr = H5Aopen_by_name(db->file, path, "axes", H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot open attribute 'axes' of '%s'",
                            db->path, path);
  int rc = read_attr_strings(attr, axes, n);
  H5Aclose(attr);
  if (rc == READ_NOMEM) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  if (rc != READ_OK)
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': attribute 'axes' of '%s' is not a string list",
                            db->path, path);
  return EWDLS_SUCCESS;
}

int ewdls_db_axes(const ewdls_db *db, const char *path, char ***axes, size_t *n) {
  quiet_state q = quiet_begin();
  int s = axes_impl(db, path, axes, n);
  quiet_end(q);
  return s;
}

/* Object exists check for attribute access (root, group or dataset). */
static int find_object(const ewdls_db *db, const char *obj_path) {
  if (!valid_path(obj_path, 1))
    return ewdls_status_set(EWDLS_EINVAL, "invalid object path '%s'", obj_path ? obj_path : "(null)");
  int e = object_type(db->file, obj_path, NULL);
  if (e < 0)
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot look up '%s' (corrupted file)",
                            db->path, obj_path);
  if (e == 0)
    return ewdls_status_set(EWDLS_EINVAL, "no object '%s' in database '%s'", obj_path, db->path);
  return EWDLS_SUCCESS;
}

static int get_attr_string_impl(const ewdls_db *db, const char *obj_path, const char *name,
                                char **value) {
  if (!db || !name || !value)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_get_attr_string: NULL argument");
  *value = NULL;
  int s = find_object(db, obj_path);
  if (s) return s;
  int rc = read_attr_string_at(db->file, obj_path, name, value);
  if (rc == 1)
    return ewdls_status_set(EWDLS_EINVAL, "'%s' in database '%s' has no attribute '%s'", obj_path,
                            db->path, name);
  if (rc == READ_NOMEM) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  if (rc != READ_OK)
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': attribute '%s' of '%s' is not a readable string",
                            db->path, name, obj_path);
  return EWDLS_SUCCESS;
}

int ewdls_db_get_attr_string(const ewdls_db *db, const char *obj_path, const char *name,
                             char **value) {
  quiet_state q = quiet_begin();
  int s = get_attr_string_impl(db, obj_path, name, value);
  quiet_end(q);
  return s;
}

static int get_attr_double_impl(const ewdls_db *db, const char *obj_path, const char *name,
                                double *value) {
  if (!db || !name || !value)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_get_attr_double: NULL argument");
  int s = find_object(db, obj_path);
  if (s) return s;
  htri_t e = H5Aexists_by_name(db->file, obj_path, name, H5P_DEFAULT);
  if (e == 0)
    return ewdls_status_set(EWDLS_EINVAL, "'%s' in database '%s' has no attribute '%s'", obj_path,
                            db->path, name);
  int ok = 0;
  double v = 0.0;
  if (e > 0) {
    hid_t attr = H5Aopen_by_name(db->file, obj_path, name, H5P_DEFAULT, H5P_DEFAULT);
    hid_t type = attr >= 0 ? H5Aget_type(attr) : H5I_INVALID_HID;
    hid_t space = attr >= 0 ? H5Aget_space(attr) : H5I_INVALID_HID;
    H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
    ok = (cls == H5T_INTEGER || cls == H5T_FLOAT) && space >= 0 &&
         H5Sget_simple_extent_npoints(space) == 1 &&
         H5Aread(attr, H5T_NATIVE_DOUBLE, &v) >= 0;
    close_id(&space, H5Sclose);
    close_id(&type, H5Tclose);
    close_id(&attr, H5Aclose);
  }
  if (!ok)
    return ewdls_status_set(EWDLS_EFORMAT,
                            "database '%s': attribute '%s' of '%s' is not a readable number",
                            db->path, name, obj_path);
  *value = v;
  return EWDLS_SUCCESS;
}

int ewdls_db_get_attr_double(const ewdls_db *db, const char *obj_path, const char *name,
                             double *value) {
  quiet_state q = quiet_begin();
  int s = get_attr_double_impl(db, obj_path, name, value);
  quiet_end(q);
  return s;
}

/* Growable string list for the iteration callbacks. */
typedef struct {
  char **items;
  size_t n, cap;
  int nomem;
} string_list;

static int list_push(string_list *l, const char *prefix, const char *name) {
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    char **items = realloc(l->items, cap * sizeof *items);
    if (!items) {
      l->nomem = 1;
      return -1;
    }
    l->items = items;
    l->cap = cap;
  }
  char *s = concat(prefix, name);
  if (!s) {
    l->nomem = 1;
    return -1;
  }
  l->items[l->n++] = s;
  return 0;
}

/* Link names of one group (H5Literate_by_name with the unversioned H5L_info_t maps to
 * the matching API in HDF5 1.10 and 1.12+).  Only hard links are followed. */
static herr_t link_cb(hid_t group, const char *name, const H5L_info_t *info, void *op_data) {
  (void)group;
  if (info->type != H5L_TYPE_HARD) return 0;
  return list_push(op_data, "", name) < 0 ? -1 : 0;
}

/* Append the datasets below group `gpath` to `out`, depth first.  H5Ovisit is not used:
 * in HDF5 1.10 a visit that fails on a corrupted file leaks internal memory, which
 * makes the library print "infinite loop closing library" at exit. */
static int list_group(hid_t file, const char *gpath, string_list *out, int depth) {
  if (depth > 64) return -1; /* deeper than any real table: a corrupted link cycle */
  string_list names = {NULL, 0, 0, 0};
  hsize_t idx = 0;
  int rc = 0;
  if (H5Literate_by_name(file, gpath, H5_INDEX_NAME, H5_ITER_INC, &idx, link_cb, &names,
                         H5P_DEFAULT) < 0) {
    out->nomem |= names.nomem;
    rc = -1;
  }
  for (size_t i = 0; rc == 0 && i < names.n; i++) {
    char *child = concat(strcmp(gpath, "/") == 0 ? "" : gpath, "/");
    char *full = child ? concat(child, names.items[i]) : NULL;
    free(child);
    if (!full || strlen(full) >= MAX_PATH_LEN) {
      out->nomem |= !full;
      free(full);
      rc = -1;
      break;
    }
    H5O_type_t t;
    if (open_type(file, full, &t) < 0) rc = -1;
    else if (t == H5O_TYPE_GROUP) rc = list_group(file, full, out, depth + 1);
    else if (t == H5O_TYPE_DATASET && list_push(out, "", full) < 0) rc = -1;
    free(full);
  }
  ewdls_db_strings_free(names.items, names.n);
  return rc;
}

static int compare_strings(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static int list_impl(const ewdls_db *db, char ***paths, size_t *n) {
  if (!db || !paths || !n) return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_list: NULL argument");
  *paths = NULL;
  *n = 0;
  string_list l = {NULL, 0, 0, 0};
  if (list_group(db->file, "/", &l, 0) < 0) {
    int nomem = l.nomem;
    ewdls_db_strings_free(l.items, l.n);
    if (nomem) return ewdls_status_set(EWDLS_ENOMEM, "out of memory listing '%s'", db->path);
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot list datasets (corrupted file)",
                            db->path);
  }
  if (l.n > 1) qsort(l.items, l.n, sizeof *l.items, compare_strings);
  *paths = l.items;
  *n = l.n;
  return EWDLS_SUCCESS;
}

int ewdls_db_list(const ewdls_db *db, char ***paths, size_t *n) {
  quiet_state q = quiet_begin();
  int s = list_impl(db, paths, n);
  quiet_end(q);
  return s;
}

static herr_t attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *op_data) {
  (void)loc;
  (void)info;
  return list_push(op_data, "", name) < 0 ? -1 : 0;
}

static int list_attrs_impl(const ewdls_db *db, const char *obj_path, char ***names, size_t *n) {
  if (!db || !names || !n)
    return ewdls_status_set(EWDLS_EINVAL, "ewdls_db_list_attrs: NULL argument");
  *names = NULL;
  *n = 0;
  int s = find_object(db, obj_path);
  if (s) return s;
  string_list l = {NULL, 0, 0, 0};
  hsize_t idx = 0;
  herr_t rc = H5Aiterate_by_name(db->file, obj_path, H5_INDEX_NAME, H5_ITER_INC, &idx, attr_cb,
                                 &l, H5P_DEFAULT);
  if (rc < 0) {
    int nomem = l.nomem;
    ewdls_db_strings_free(l.items, l.n);
    if (nomem) return ewdls_status_set(EWDLS_ENOMEM, "out of memory listing attributes");
    return ewdls_status_set(EWDLS_EFORMAT, "database '%s': cannot list attributes of '%s'",
                            db->path, obj_path);
  }
  if (l.n > 1) qsort(l.items, l.n, sizeof *l.items, compare_strings);
  *names = l.items;
  *n = l.n;
  return EWDLS_SUCCESS;
}

int ewdls_db_list_attrs(const ewdls_db *db, const char *obj_path, char ***names, size_t *n) {
  quiet_state q = quiet_begin();
  int s = list_attrs_impl(db, obj_path, names, n);
  quiet_end(q);
  return s;
}

void ewdls_db_strings_free(char **strings, size_t n) {
  if (!strings) return;
  for (size_t i = 0; i < n; i++) free(strings[i]);
  free(strings);
}
