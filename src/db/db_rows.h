/* db_rows.h: whole rows of a data set read chunk by chunk, past HDF5's filter pipeline
 * (internal to src/db; used by ewdls_db_read_rows, db.c). */
#ifndef EWDLS_DB_ROWS_H
#define EWDLS_DB_ROWS_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

/* HDF5's Fletcher-32 checksum of len bytes (H5_checksum_fletcher32, the one its Fletcher-32
 * filter stores after each chunk): the same 32-bit value, four 16-bit words per step. */
uint32_t db_fletcher32(const void *data, size_t len);

/* Rows first .. first+count-1 of the open data set ds (dims[0..rank) its shape) into buf as
 * native doubles, when its layout allows reading the stored chunks as they are: one chunk
 * per row (chunk shape 1 x dims[1] x ...), the Fletcher-32 filter alone (no shuffle or
 * deflate), stored as native doubles.  Each chunk's checksum is verified here (db_fletcher32)
 * instead of by the filter.  1: the rows are in buf; 0: not that layout, or a chunk that is not
 * exactly data plus a matching checksum (buf may then hold anything: the caller reads the rows
 * through H5Dread, which reports a damaged chunk as always); -1: out of memory. */
int db_rows_direct(hid_t ds, const size_t *dims, int rank, size_t first, size_t count, double *buf);

#endif
