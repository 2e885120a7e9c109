/* query_common.h: what every ewdls-query subcommand shares: the database and the
 * output options. */
#ifndef QUERY_COMMON_H
#define QUERY_COMMON_H

#include "ewdls_cli.h"
#include "ewdls_db.h"

/* The --db option of every subcommand. */
#define QUERY_OPT_DB {"db", 1, "FILE", "database (default: $EWDLS_DB or the shipped tables/ewdls.h5)", NULL}

/* Open the database named by --db, else $EWDLS_DB, else the shipped
 * tables/ewdls.h5 (EWDLS_DEFAULT_DB, set at build time). */
int query_open_db(const char *db_option, ewdls_db **db);

/* Parse --format and the --errors flag shared by all tabular subcommands. */
int query_output_options(const ewdls_cli_option *opts, size_t nopts, ewdls_format *fmt, int *errors);

/* The Delta(z1) table of /self as a G2 interpolant (NULL + status if the database
 * has no /self group). */
struct ewdls_g2_table;
int query_load_g2_table(const ewdls_db *db, struct ewdls_g2_table **t);

/* G1 and G2 at kd: out[0..3] = G1_perp, G1_par, G2_perp, G2_par; err likewise. */
struct ewdls_average_workspace;
int query_g_values(const struct ewdls_g2_table *t, double kd, struct ewdls_average_workspace *w, double out[4],
                   double err[4]);

int query_cmd_g(int argc, char **argv);
int query_cmd_table1(int argc, char **argv);
int query_cmd_s2(int argc, char **argv);
int query_cmd_info(int argc, char **argv);
int query_cmd_dsb(int argc, char **argv);
int query_cmd_scene(int argc, char **argv);

#endif
