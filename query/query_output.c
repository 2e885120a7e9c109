/* query_output.c: provenance, output choices and the max_abs_err bound (query_output.h). */
#include "query_output.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int query_set_units(ewdls_cli_table *t, size_t n, const char *const *names, const char *const *units) {
  int s = EWDLS_SUCCESS;
  for (size_t i = 0; i < n && !s; i++) s = ewdls_cli_table_set_units(t, names[i], units[i]);
  return s;
}

void query_fold(ewdls_cli_table *t, size_t n, const char *const *names) {
  for (size_t i = 0; i < n; i++) ewdls_cli_table_fold_constant(t, names[i]);
}

/* The value of "key": "VALUE" in the generator's parameters JSON (gen/provenance.c
 * writes flat strings for accuracy and scene), copied to out; "" if absent. */
static void json_string_field(const char *json, const char *key, char *out, size_t n) {
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\": \"", key);
  const char *p = json ? strstr(json, pat) : NULL;
  out[0] = '\0';
  if (!p) return;
  p += strlen(pat);
  size_t i = 0;
  for (; p[i] && p[i] != '"' && i + 1 < n; i++) out[i] = p[i];
  out[i] = '\0';
}

static int provenance(ewdls_cli_table *t, const ewdls_db *db) {
  static const char *const attrs[] = {"program_version", "git_commit", "created"};
  int s = EWDLS_SUCCESS;
  for (size_t i = 0; i < 3 && !s; i++) {
    char *v = NULL;
    if (ewdls_db_get_attr_string(db, "/", attrs[i], &v) == EWDLS_SUCCESS) s = ewdls_cli_table_set_meta(t, "database", attrs[i], v);
    free(v);
  }
  double schema;
  char buf[64];
  if (!s && ewdls_db_get_attr_double(db, "/", "schema_version", &schema) == EWDLS_SUCCESS) {
    snprintf(buf, sizeof buf, "%g", schema);
    s = ewdls_cli_table_set_meta(t, "database", "schema_version", buf);
  }
  char *params = NULL;
  if (!s && ewdls_db_get_attr_string(db, "/", "parameters", &params) == EWDLS_SUCCESS) {
    json_string_field(params, "accuracy", buf, sizeof buf);
    if (*buf) s = ewdls_cli_table_set_meta(t, "database", "accuracy", buf);
    json_string_field(params, "scene", buf, sizeof buf);
    if (!s && *buf) s = ewdls_cli_table_set_meta(t, "database", "scene", buf);
  }
  free(params);
  ewdls_status_clear(); /* a missing attribute is not an error of the query */
  return s;
}

int query_finish(const char *prog, int status, ewdls_cli_table *t, const ewdls_cli_output *out,
                 const ewdls_db *db) {
  if (!status && t) {
    ewdls_cli_table_set_digits(t, out->digits);
    ewdls_cli_table_show_errors(t, out->errors);
    if (db && out->format == EWDLS_FORMAT_JSON) status = provenance(t, db);
  }
  return ewdls_cli_finish(prog, status, t, out->format);
}

unsigned query_gamma_error_flags(const ewdls_cli_output *out) {
  if (out->errors) return 0u;
  return out->format == EWDLS_FORMAT_TABLE ? EWDLS_GAMMA_VALUES_ONLY : EWDLS_GAMMA_NO_ESTIMATES;
}

int query_h2_bounds(const ewdls_db *db, query_h2_bound *b) {
  static const char *const paths[5] = {"/h2/H_par", "/h2/H_perp", "/h2/H_I", "/h2/H_R", "/h2/S2_dist"};
  double *v[5] = {&b->h_par, &b->h_perp, &b->h_i, &b->h_r, &b->s2_dist};
  for (int i = 0; i < 5; i++)
    if (ewdls_db_get_attr_double(db, paths[i], "max_abs_err", v[i]) != EWDLS_SUCCESS || !(*v[i] >= 0)) *v[i] = NAN;
  b->s1_kd = NAN, b->s1 = NAN;
  ewdls_status_clear();
  return EWDLS_SUCCESS;
}

/* S1 = exp(-kappa a) at kd (kd = kappa d = 2 kappa a), computed once per kd: the same double
 * at every point of a scan. */
static double bound_s1(query_h2_bound *b, double kd) {
  if (!(b->s1_kd == kd)) b->s1 = exp(-0.5 * kd), b->s1_kd = kd;
  return b->s1;
}

void query_dist_add_bound(query_h2_bound *b, double kd, ewdls_gamma_dist *d) {
  const double s1 = bound_s1(b, kd);
  d->h_par.err += b->h_par / s1, d->h_perp.err += b->h_perp / s1;
  d->h_i.err += b->h_i / s1, d->h_r.err += b->h_r / s1;
  d->s2_dist.err += b->s2_dist / s1;
}

void query_gamma_add_bound(query_h2_bound *b, double kd, double qpar, double qperp, double phi,
                           ewdls_gamma_parts *o) {
  const double s1 = bound_s1(b, kd);
  const double w_par = qpar * qpar, w_perp = 0.25 * kd * kd + qperp * qperp; /* ewdls_gamma.h */
  const double e2 = (w_par * (b->h_par + fabs(o->self.g1_par.val) * b->s2_dist) +
                     w_perp * (b->h_perp + fabs(o->self.g1_perp.val) * b->s2_dist) + 0.5 * kd * qpar * b->h_i +
                     qpar * fabs(qperp) * b->h_r) / s1;
  query_dist_add_bound(b, kd, &o->dist);
  o->gamma2.err += e2;
  o->gamma.err += phi * e2;
}
