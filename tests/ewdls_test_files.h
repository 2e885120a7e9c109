/* ewdls_test_files.h: file helpers shared by the database tests (test_db.c,
 * test_db_fuzz.c): whole-file read/write, raw-HDF5 edits that the ewdls_db layer
 * refuses on purpose (rewriting schema_version, deleting a group), chunk locations, and
 * running one case in a forked child.  Include after _POSIX_C_SOURCE is defined. */
#ifndef EWDLS_TEST_FILES_H
#define EWDLS_TEST_FILES_H

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

/* The whole file into a malloc'd buffer.  0 on success. */
static inline int read_bytes(const char *p, unsigned char **buf, size_t *n) {
  FILE *f = fopen(p, "rb");
  *buf = NULL;
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  *buf = malloc(len > 0 ? (size_t)len : 1);
  size_t got = *buf ? fread(*buf, 1, (size_t)len, f) : 0;
  fclose(f);
  if (!*buf || got != (size_t)len) {
    free(*buf);
    *buf = NULL;
    return -1;
  }
  *n = got;
  return 0;
}

static inline int write_bytes(const char *p, const unsigned char *buf, size_t n) {
  FILE *f = fopen(p, "wb");
  if (!f) return -1;
  size_t put = fwrite(buf, 1, n, f);
  return (fclose(f) == 0 && put == n) ? 0 : -1;
}

/* Set byte `off` of an existing file to v in place (a fuzz case on a large copy costs
 * two one-byte writes instead of rewriting the file). */
static inline int patch_byte(const char *p, size_t off, unsigned char v) {
  FILE *f = fopen(p, "r+b");
  if (!f) return -1;
  int rc = (fseek(f, (long)off, SEEK_SET) == 0 && fputc(v, f) == v) ? 0 : -1;
  return (fclose(f) == 0) ? rc : -1;
}

/* Overwrite (remove = 0) or delete (remove = 1) the root attribute schema_version of an
 * existing file with raw HDF5. */
static inline int set_schema_version(const char *p, int version, int remove) {
  hid_t f = H5Fopen(p, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return -1;
  int rc = H5Adelete(f, "schema_version") < 0 ? -1 : 0;
  if (!rc && !remove) {
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(f, "schema_version", H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    rc = (a < 0 || H5Awrite(a, H5T_NATIVE_INT, &version) < 0) ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
  }
  return H5Fclose(f) < 0 ? -1 : rc;
}

/* Delete the link `link` (a group or dataset) of an existing file. */
static inline int delete_link(const char *p, const char *link) {
  hid_t f = H5Fopen(p, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return -1;
  int rc = H5Ldelete(f, link, H5P_DEFAULT) < 0 ? -1 : 0;
  return H5Fclose(f) < 0 ? -1 : rc;
}

/* File offsets and sizes of the first `max` chunks of a dataset, by HDF5 itself;
 * returns how many were found. */
static inline int chunks_of(const char *p, const char *ds, haddr_t *addr, hsize_t *size, int max) {
  hid_t f = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return 0;
  hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
  hsize_t nchunks = 0, offset[32];
  unsigned mask = 0;
  int k = 0;
  if (sp >= 0 && H5Dget_num_chunks(d, sp, &nchunks) >= 0)
    for (hsize_t i = 0; i < nchunks && k < max; i++)
      if (H5Dget_chunk_info(d, sp, i, offset, &mask, &addr[k], &size[k]) >= 0) k++;
  if (sp >= 0) H5Sclose(sp);
  if (d >= 0) H5Dclose(d);
  H5Fclose(f);
  return k;
}

/* File offset and size of the object header of `path` ("/" for the root group). */
static inline int object_header(const char *p, const char *path, haddr_t *addr, hsize_t *size) {
  hid_t f = H5Fopen(p, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  hid_t o = H5Oopen(f, path, H5P_DEFAULT);
  H5O_info_t info;
  int rc = (o >= 0 && H5Oget_info2(o, &info, H5O_INFO_BASIC | H5O_INFO_HDR) >= 0) ? 0 : -1;
  if (!rc) *addr = info.addr, *size = info.hdr.space.total;
  if (o >= 0) H5Oclose(o);
  H5Fclose(f);
  return rc;
}

/* fn(arg) (a result >= 0) in a forked child, so that a crash is reported as a failure
 * instead of ending the test, and so that HDF5's own leaks on corrupted object headers
 * (HDF5 1.10 loses the continuation-message list, HDFGroup/hdf5#6386, and then prints
 * "infinite loop closing library" at exit) stay in the child, which leaves with _exit.
 * The result travels through a pipe (under valgrind the child's exit code may be
 * replaced).  Returns it, -signal if the child crashed, -1000 if it vanished; runs
 * fn in this process if there is no pipe or fork. */
static inline int run_in_child(int (*fn)(void *), void *arg) {
  int fds[2];
  fflush(NULL);
  if (pipe(fds) != 0) return fn(arg);
  pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return fn(arg);
  }
  if (pid == 0) {
    close(fds[0]);
    int code = fn(arg);
    ssize_t put = write(fds[1], &code, sizeof code);
    _exit(put == (ssize_t)sizeof code ? 0 : 1);
  }
  close(fds[1]);
  int code = -1000, wst = 0;
  ssize_t got = read(fds[0], &code, sizeof code);
  close(fds[0]);
  if (waitpid(pid, &wst, 0) != pid) return -1000;
  if (WIFSIGNALED(wst)) return -WTERMSIG(wst);
  return got == (ssize_t)sizeof code ? code : -1000;
}

#endif
