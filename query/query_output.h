/* query_output.h: what the tabular subcommands of ewdls-query add to their tables
 * before printing (docs/query.md "Output"): the database's provenance in the JSON
 * object, the --digits and --errors choices of the table format, and, for queries that
 * read no per-point error data (EWDLS_GAMMA_VALUES_ONLY), a bound of the stored /h2
 * errors from the data sets' max_abs_err attributes, so that the default table still
 * rounds every value to the digits its error supports. */
#ifndef QUERY_OUTPUT_H
#define QUERY_OUTPUT_H

#include "ewdls_cli.h"
#include "ewdls_db.h"
#include "ewdls_gamma.h"

/* Units of the printed quantities (docs/conventions.md §1): rates in D0/d^2, H in mu0,
 * G and D in D0, Q d, kd dimensionless. */
#define QUERY_UNIT_RATE "D0/d^2"
#define QUERY_UNIT_MU0 "mu0"
#define QUERY_UNIT_D0 "D0"
#define QUERY_UNIT_DEG "deg"

/* --errors of the subcommands whose errors are part of every output (fit, fit-series,
 * model --apparent: fit-series reads fit's Gamma_err): accepted, so that --errors works
 * on every subcommand, and changes nothing. */
#define QUERY_OPT_ERRORS_ALWAYS {"errors", 0, "", "errors are always printed here (accepted on every subcommand)", NULL}

/* Units for several columns at once: names[i] gets units[i]. */
int query_set_units(ewdls_cli_table *t, size_t n, const char *const *names, const char *const *units);

/* The fixed parameters of a scan: in the table format, each of names[0..n) that is the
 * same in every row is printed once above the table (ewdls_cli_table_fold_constant). */
void query_fold(ewdls_cli_table *t, size_t n, const char *const *names);

/* The end of a tabular subcommand: the table gets --digits, --errors (error columns
 * shown or used only for rounding) and, with db, the provenance group "database"
 * (program_version, git_commit, created, schema_version, accuracy) of the JSON object;
 * then ewdls_cli_finish.  Returns the exit status. */
int query_finish(const char *prog, int status, ewdls_cli_table *t, const ewdls_cli_output *out,
                 const ewdls_db *db);

/* The src/gamma load flags for the errors a query prints: with --errors none (stored errors
 * and estimates); without, EWDLS_GAMMA_VALUES_ONLY in the table format (its digits follow
 * the estimate plus the max_abs_err bound below) and EWDLS_GAMMA_NO_ESTIMATES in CSV and
 * JSON, which print no error at all (the values are the same to the bit). */
unsigned query_gamma_error_flags(const ewdls_cli_output *out);

/* The max_abs_err attributes of the five /h2 data sets (H_par, H_perp, H_I, H_R,
 * S2_dist; docs/database.md "Contents"): the largest stored error over the grid.  A
 * data set without the attribute gives NaN (unknown). */
typedef struct {
  double h_par, h_perp, h_i, h_r, s2_dist;
  double s1_kd, s1; /* S1 at the last kd the bound was added at (a scan has one kd) */
} query_h2_bound;
int query_h2_bounds(const ewdls_db *db, query_h2_bound *b);

/* For a values-only table (no stored /h2 errors in o): add to the errors of the
 * distinct parts, Gamma2 and Gamma the bound b propagated linearly through the formulas
 * of ewdls_gamma.h (the tables are divided by S1 = exp(-kd/2), so is their error):
 *   err H_c += b_c/S1,  err S2_dist += b_S/S1,
 *   err Gamma2 += sum_c w_c (b_c + G1_c b_S)/S1 + [(kd/2) qpar b_I + qpar |qperp| b_R]/S1,
 *   err Gamma += phi (that).
 * A bound over the whole grid: at kd far from where the maximum sits (the stored errors
 * fall with S1 towards large kd) it exceeds the per-point error by orders of magnitude,
 * which is why the table keeps at least 3 significant digits; --errors reads the
 * per-point errors. */
void query_gamma_add_bound(query_h2_bound *b, double kd, double qpar, double qperp, double phi,
                           ewdls_gamma_parts *o);
void query_dist_add_bound(query_h2_bound *b, double kd, ewdls_gamma_dist *d);

#endif
