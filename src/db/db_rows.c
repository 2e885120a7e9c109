/* db_rows.c: rows of a data set read as stored chunks (db_rows.h).
 *
 * Why: a gamma query reads 40 chunks of /h2 values (3.3 MB, docs/query.md "Cost"); through
 * H5Dread each is read into HDF5's chunk buffer, checked by the Fletcher-32 filter one
 * 16-bit word per step (a chain of dependent additions) and copied out.  Read with
 * H5Dread_chunk straight into the caller's rows and checked four words per step, the same
 * bytes cost a third of the time.  Only the layout the generator writes for /h2 values
 * qualifies (docs/database.md "Layout": one chunk per kd slice, values uncompressed, every
 * chunk with Fletcher-32); anything else, and any chunk whose checksum does not match,
 * goes through H5Dread as before, which then reports the damage. */
#include "db_rows.h"

#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ewdls_db.h"

/* HDF5's H5_checksum_fletcher32 (H5checksum.c): big-endian 16-bit words w_i; sum1 += w,
 * sum2 += sum1 per word; both folded, (s & 0xffff) + (s >> 16), after every 360 words and
 * after a last odd byte (taken as w = byte << 8), then folded once more; the checksum is
 * sum2 << 16 | sum1.  Over n = 8k words of a block, sum2 gains n sum1 + sum_i (n - i) w_i and
 * sum1 gains sum_i w_i; with i = 8m + l, n - i = 8 (k - m) - l, so both come from LANES
 * independent Fletcher sums a_l += w_{8m+l}, b_l += a_l (additions only: the compiler runs the
 * lanes in vector registers) as sum_l a_l and 8 sum_l b_l - sum_l l a_l.  Unsigned arithmetic
 * is exact modulo 2^32 in any order, so the sums are the same integers at every fold. */
#define LANES 8

/* The lanes' sums over k steps of LANES words from d (a, b zero on entry). */
static void lanes(const unsigned char *d, size_t k, uint32_t a[LANES], uint32_t b[LANES]) {
#if defined(__SSE2__)
  /* SSE2 (every x86-64): the 8 words of a step byte-swapped to integers in one register,
   * widened to two registers of 4 x 32 bits */
  const __m128i z = _mm_setzero_si128();
  __m128i a0 = z, a1 = z, b0 = z, b1 = z;
  for (size_t m = 0; m < k; m++, d += 2 * LANES) {
    __m128i x = _mm_loadu_si128((const __m128i *)(const void *)d);
    x = _mm_or_si128(_mm_slli_epi16(x, 8), _mm_srli_epi16(x, 8));
    a0 = _mm_add_epi32(a0, _mm_unpacklo_epi16(x, z));
    a1 = _mm_add_epi32(a1, _mm_unpackhi_epi16(x, z));
    b0 = _mm_add_epi32(b0, a0);
    b1 = _mm_add_epi32(b1, a1);
  }
  _mm_storeu_si128((__m128i *)(void *)a, a0);
  _mm_storeu_si128((__m128i *)(void *)(a + 4), a1);
  _mm_storeu_si128((__m128i *)(void *)b, b0);
  _mm_storeu_si128((__m128i *)(void *)(b + 4), b1);
#else
  for (size_t m = 0; m < k; m++, d += 2 * LANES)
    for (int l = 0; l < LANES; l++) {
      a[l] += (uint32_t)d[2 * l] << 8 | d[2 * l + 1];
      b[l] += a[l];
    }
#endif
}

uint32_t db_fletcher32(const void *data, size_t len) {
  const unsigned char *d = data;
  size_t words = len / 2;
  uint32_t s1 = 0, s2 = 0;
  while (words) {
    size_t t = words > 360 ? 360 : words; /* HDF5's block (its sums stay below 2^32) */
    words -= t;
    const size_t k = t / LANES;
    uint32_t a[LANES] = {0}, b[LANES] = {0};
    lanes(d, k, a, b);
    d += k * 2 * LANES;
    uint32_t sa = 0, sb = 0, la = 0;
    for (int l = 0; l < LANES; l++) sa += a[l], sb += b[l], la += (uint32_t)l * a[l];
    s2 += (uint32_t)(k * LANES) * s1 + LANES * sb - la;
    s1 += sa;
    for (t -= k * LANES; t; t--, d += 2) {
      s1 += (uint32_t)d[0] << 8 | d[1];
      s2 += s1;
    }
    s1 = (s1 & 0xffff) + (s1 >> 16);
    s2 = (s2 & 0xffff) + (s2 >> 16);
  }
  if (len % 2) {
    s1 += (uint32_t)d[0] << 8;
    s2 += s1;
    s1 = (s1 & 0xffff) + (s1 >> 16);
    s2 = (s2 & 0xffff) + (s2 >> 16);
  }
  s1 = (s1 & 0xffff) + (s1 >> 16);
  s2 = (s2 & 0xffff) + (s2 >> 16);
  return s2 << 16 | s1;
}

/* The Fletcher-32 filter appends its checksum as 4 bytes, least significant first
 * (H5Zfletcher32.c, UINT32ENCODE). */
#define CHECKSUM_BYTES 4

/* ds is chunked one row per chunk, filtered by Fletcher-32 alone, and stored as native
 * doubles. */
static int direct_layout(hid_t ds, const size_t *dims, int rank) {
  int ok = 0;
  hid_t dcpl = H5Dget_create_plist(ds), type = H5Dget_type(ds);
  if (dcpl >= 0 && type >= 0 && H5Tequal(type, H5T_NATIVE_DOUBLE) > 0 && H5Pget_layout(dcpl) == H5D_CHUNKED &&
      H5Pget_nfilters(dcpl) == 1) {
    unsigned flags = 0, config = 0;
    size_t nelmts = 0;
    hsize_t chunk[EWDLS_DB_MAX_RANK];
    ok = H5Pget_filter2(dcpl, 0, &flags, &nelmts, NULL, 0, NULL, &config) == H5Z_FILTER_FLETCHER32 &&
         H5Pget_chunk(dcpl, rank, chunk) == rank && chunk[0] == 1;
    for (int k = 1; ok && k < rank; k++) ok = chunk[k] == (hsize_t)dims[k];
  }
  if (dcpl >= 0) H5Pclose(dcpl);
  if (type >= 0) H5Tclose(type);
  return ok;
}

int db_rows_direct(hid_t ds, const size_t *dims, int rank, size_t first, size_t count, double *buf) {
  if (rank < 1 || rank > EWDLS_DB_MAX_RANK || count < 1 || !direct_layout(ds, dims, rank)) return 0;
  size_t row = sizeof(double);
  for (int k = 1; k < rank; k++) row *= dims[k];
  /* a chunk is its row and the checksum after it: read into the caller's rows in order, each
   * checksum lands on the next row's first bytes before that row is read; the last row
   * through a scratch chunk */
  unsigned char *last = malloc(row + CHECKSUM_BYTES);
  if (!last) return -1;
  int ok = 1;
  for (size_t j = 0; ok && j < count; j++) {
    hsize_t off[EWDLS_DB_MAX_RANK] = {0}, bytes = 0;
    off[0] = (hsize_t)(first + j);
    unsigned char *dst = j + 1 < count ? (unsigned char *)buf + j * row : last;
    uint32_t mask = 0;
    ok = H5Dget_chunk_storage_size(ds, off, &bytes) >= 0 && bytes == row + CHECKSUM_BYTES &&
         H5Dread_chunk(ds, H5P_DEFAULT, off, &mask, dst) >= 0 && mask == 0; /* mask 0: the filter was applied */
    if (ok) {
      const unsigned char *c = dst + row;
      const uint32_t stored = (uint32_t)c[0] | (uint32_t)c[1] << 8 | (uint32_t)c[2] << 16 | (uint32_t)c[3] << 24;
      ok = stored == db_fletcher32(dst, row);
    }
    if (ok && dst == last) memcpy((unsigned char *)buf + j * row, last, row);
  }
  free(last);
  return ok;
}
