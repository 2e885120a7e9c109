/* query_common.h: what every ewdls-query subcommand shares: the frame of a tabular
 * subcommand (query_run), the database and the output options. */
#ifndef QUERY_COMMON_H
#define QUERY_COMMON_H

#include "ewdls_cli.h"
#include "ewdls_db.h"
#include "ewdls_schema.h"

/* The --db option of every subcommand. */
#define QUERY_OPT_DB                                                                                         \
  {"db", 1, "FILE",                                                                                          \
   "database (default: $EWDLS_DB, else PREFIX/share/ewdls/ewdls.h5, else a build tree's tables/ewdls.h5)", NULL}

/* Open the database named by --db, else $EWDLS_DB, else the installed or the source
 * tree's ewdls.h5 (query_locate_db).  Failures name --db or EWDLS_DB. */
int query_open_db(const char *db_option, ewdls_db **db);
/* The same for a path query_locate_db found (source: the name for messages). */
int query_open_db_path(const char *path, const char *source, ewdls_db **db);

/* Data files (query/query_locate.c, README "Install"): the database's path by the
 * documented order (*source: "--db" or "EWDLS_DB", the name to put in a message), and
 * any other shipped file (table1.csv) from the installed data directory or, for the
 * program of a build tree, the source tree's tables/.  EWDLS_EIO with a one-line
 * message listing the places looked in.  Never the current directory. */
#define QUERY_PATH_MAX 4096
int query_locate_db(const char *db_option, char *path, size_t n, const char **source);
int query_locate_data(const char *name, char *path, size_t n);

/* The output options of the tabular subcommands, in their help order. */
#define QUERY_OPTS_OUTPUT EWDLS_CLI_OPTS_OUTPUT, QUERY_OPT_DB

/* ---- the frame of a tabular subcommand: parse, answer --help, run the body, print its
 * table (query_finish: --digits, --errors, the database's provenance in JSON) or its
 * message, free the table and the database.  The body owns everything else it allocates. */
typedef struct {
  const char *prog;       /* "ewdls-query NAME", for messages */
  ewdls_cli_option *opts; /* parsed */
  size_t nopts;
  ewdls_cli_output out;   /* --format, --errors, --digits */
  ewdls_db *db;           /* NULL, or the database the body opened (query_run_open_db) */
  ewdls_cli_table *t;     /* NULL, or the table the body filled: printed when it returns 0 */
} query_run;

/* ewdls_cli_begin_output (usage and description for --help), then body(r); returns the
 * exit status (ewdls_cli_finish's). */
int query_run_command(int argc, char **argv, const char *prog, ewdls_cli_option *opts, size_t nopts,
                      const char *usage, const char *description, int (*body)(query_run *r));
/* The value of option `name` (ewdls_cli_value). */
const char *query_run_value(const query_run *r, const char *name);
/* --db (query_open_db) into r->db. */
int query_run_open_db(query_run *r);

/* --kd LIST (EWDLS_EINVAL "--kd: required" if `required` and absent), every value in
 * [1e-3, 1e3], the range of the /g1 grid (EWDLS_SCHEMA_KD_MIN .. EWDLS_SCHEMA_KD_MAX);
 * QUERY_OPT_KD_LIST is its option. */
#define QUERY_OPT_KD_LIST {"kd", 1, "LIST", "kappa d values: a,b,c or start:stop:step (1e-3 <= kd <= 1e3)", NULL}
int query_kd_list(const ewdls_cli_option *opts, size_t nopts, int required, double **kd, size_t *n);

/* --kd K, required, a number > 0. */
int query_positive_kd(const ewdls_cli_option *opts, size_t nopts, double *kd);

/* The current status message prefixed with "--db: " (the argument the user can act on);
 * returns status. */
int query_db_error(int status);

/* G1 and G2 as `ewdls-query g` gets them: the fast path (interpolated /g1, /g2 tables,
 * src/gamma; microseconds per kd), and for kd outside the /g2 grid the direct path (G1
 * from the exact mobilities, G2 averaged over the Delta(z1) table of /self). */
struct ewdls_g2_table;
struct ewdls_gamma_table;
struct ewdls_average_workspace;
typedef struct {
  struct ewdls_g2_table *g2;       /* /self as a G2 interpolant (the direct path) */
  struct ewdls_gamma_table *gt;    /* /g1, /g2 (EWDLS_GAMMA_SELF) */
  struct ewdls_average_workspace *w;
} query_g;
/* Load both and a workspace into *g (all NULL first; on failure what was loaded stays for
 * query_g_free); messages name --db. */
int query_g_load(const ewdls_db *db, query_g *g);
/* At kd: out[0..3] = G1_perp, G1_par, G2_perp, G2_par; err likewise. */
int query_g_eval(query_g *g, double kd, double out[4], double err[4]);
void query_g_free(query_g *g);

int query_cmd_g(int argc, char **argv);
int query_cmd_table1(int argc, char **argv);
int query_cmd_s2(int argc, char **argv);
int query_cmd_info(int argc, char **argv);
int query_cmd_dsb(int argc, char **argv);
int query_cmd_scene(int argc, char **argv);

/* ---- the gamma-module subcommands (gamma, h2, isosbestic; s2 uses /h2 too).  Their
 * shared helpers live in query/cmd_gamma.c. */
#include "ewdls_gamma.h"
#include "ewdls_plot.h"

/* Load the tables of src/gamma; failures name --db. */
int query_gamma_load(const ewdls_db *db, unsigned what, ewdls_gamma_table **t);

/* v[0..n) within the stored axis `axis` of ewdls_gamma_axis (-1 /g2 kd, 0 /h2 kd,
 * 1 qperp, 2 qpar), else EWDLS_ERANGE naming option opt and the grid. */
int query_gamma_check(const ewdls_gamma_table *t, int axis, const char *opt, const double *v, size_t n);

/* --kd LIST --qperp QP|LIST --qpar LIST|QP: a Q_par scan, or a Q_perp scan if --qperp
 * is the list (at most one of them may have several values), at each kd. */
#define QUERY_OPTS_SCAN                                                                                      \
  {"kd", 1, "LIST", "kappa d value(s) (within the /h2 grid)", NULL},                                         \
      {"qperp", 1, "QP|LIST", "Q_perp d (a list for a Q_perp scan)", NULL},                                  \
      {"qpar", 1, "LIST|QP", "Q_par d values: a,b,c or start:stop:step (one value for a Q_perp scan)", NULL}
typedef struct {
  double kd;   /* kds[0] */
  double *kds; /* the --kd list (outermost loop of the rows) */
  size_t nkd;
  double *qpar, *qperp;
  size_t nqpar, nqperp;
  int scan_qperp;
} query_scan;
int query_scan_options(const ewdls_cli_option *opts, size_t nopts, query_scan *sc);
int query_scan_check(const ewdls_gamma_table *t, const query_scan *sc); /* every kd, qperp, qpar in /h2 */
/* Tell t the scan's qperp range, so that its /h2 plans hold the nodes the scan reads only
 * (ewdls_gamma_table_qperp_range: the same results, docs/query.md "Cost"). */
int query_scan_hint(ewdls_gamma_table *t, const query_scan *sc);
void query_scan_free(query_scan *sc);

/* --phi LIST in [0, 0.5); query_phi_warn prints the one-line warning above 0.25. */
#define QUERY_OPT_PHI {"phi", 1, "LIST", "volume fractions, 0 <= phi < 0.5 (warning above 0.25)", NULL}
int query_phi_list(const char *text, double **phi, size_t *n, double *phi_max);
void query_phi_warn(const char *prog, double phi_max);

/* A table with key columns, result columns and (errors) their _err columns;
 * rows from ewdls_result values. */
#define QUERY_MAX_COLS 64
int query_result_table(size_t nkeys, const char *const *keys, size_t nres, const char *const *res, int errors,
                       ewdls_cli_table **t);
int query_result_row(ewdls_cli_table *t, size_t nkeys, const double *keys, size_t nres, const ewdls_result *r,
                     int errors);

/* --plot FILE: check the extension (.svg, .png) up front; write naming --plot. */
int query_plot_option(const char *path);
int query_plot_write(const char *path, const ewdls_plot_spec *spec);

int query_cmd_gamma(int argc, char **argv);
int query_cmd_h2(int argc, char **argv);
int query_cmd_isosbestic(int argc, char **argv);

/* ---- correlation functions (src/correlation, docs/correlation.md) */
int query_cmd_moments(int argc, char **argv);
int query_cmd_model(int argc, char **argv);
int query_cmd_fit(int argc, char **argv);
int query_cmd_fit_series(int argc, char **argv);

#endif
