/* table.c: collect numeric rows, then print them as table, CSV or JSON. */
#include "ewdls_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_number.h"

/* One metadata entry of the JSON object: "group": {"key": "value", ...}. */
typedef struct {
  char *group, *key, *value;
} meta_entry;

struct ewdls_cli_table {
  size_t ncols, nrows, cap;
  char **names;
  char **units; /* per column, NULL: none given */
  double *data;
  char **text; /* nrows x ncols text cells (NULL: numeric), allocated on the first text row */
  int show_errors; /* 0: the error columns are not printed (the table still rounds to them) */
  int digits;      /* > 0: significant digits of every table cell (--digits) */
  unsigned char *fold; /* per column: 1 print once above the table when constant, 2 not in the table */
  meta_entry *meta;
  size_t nmeta;
};

static char *copy_string(const char *s) {
  const size_t len = strlen(s) + 1;
  char *c = malloc(len);
  if (c) memcpy(c, s, len);
  return c;
}

int ewdls_cli_table_alloc(size_t ncols, const char *const *names, ewdls_cli_table **out) {
  ewdls_cli_table *t = calloc(1, sizeof *t);
  *out = NULL;
  if (!t || !(t->names = calloc(ncols, sizeof *t->names)) || !(t->units = calloc(ncols, sizeof *t->units)) ||
      !(t->fold = calloc(ncols ? ncols : 1, 1))) {
    if (t) free(t->names), free(t->units);
    free(t);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  }
  t->ncols = ncols;
  t->show_errors = 1;
  for (size_t j = 0; j < ncols; j++) {
    size_t len = strlen(names[j]) + 1;
    t->names[j] = malloc(len);
    if (!t->names[j]) {
      ewdls_cli_table_free(t);
      return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
    }
    memcpy(t->names[j], names[j], len);
  }
  *out = t;
  return EWDLS_SUCCESS;
}

void ewdls_cli_table_free(ewdls_cli_table *t) {
  if (!t) return;
  for (size_t j = 0; j < t->ncols; j++) free(t->names[j]), free(t->units[j]);
  for (size_t i = 0; i < t->nmeta; i++) free(t->meta[i].group), free(t->meta[i].key), free(t->meta[i].value);
  free(t->meta);
  free(t->units);
  free(t->fold);
  if (t->text)
    for (size_t i = 0; i < t->nrows * t->ncols; i++) free(t->text[i]);
  free(t->text);
  free(t->names);
  free(t->data);
  free(t);
}

int ewdls_cli_table_add_row(ewdls_cli_table *t, const double *row) { return ewdls_cli_table_add_row_text(t, row, NULL); }

int ewdls_cli_table_add_row_text(ewdls_cli_table *t, const double *row, const char *const *text) {
  if (t->nrows == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 16;
    double *d = realloc(t->data, cap * t->ncols * sizeof *d);
    if (!d) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
    t->data = d;
    if (t->text) {
      char **x = realloc(t->text, cap * t->ncols * sizeof *x);
      if (!x) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
      memset(x + t->cap * t->ncols, 0, (cap - t->cap) * t->ncols * sizeof *x);
      t->text = x;
    }
    t->cap = cap;
  }
  if (text && !t->text) {
    t->text = calloc(t->cap * t->ncols, sizeof *t->text);
    if (!t->text) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  }
  memcpy(t->data + t->nrows * t->ncols, row, t->ncols * sizeof *row);
  for (size_t j = 0; text && j < t->ncols; j++) {
    if (!text[j]) continue;
    size_t len = strlen(text[j]) + 1;
    char *c = malloc(len);
    if (!c) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
    memcpy(c, text[j], len);
    t->text[t->nrows * t->ncols + j] = c;
  }
  t->nrows++;
  return EWDLS_SUCCESS;
}

static const char *cell_text(const ewdls_cli_table *t, size_t i, size_t j) {
  return t->text ? t->text[i * t->ncols + j] : NULL;
}

static int column(const ewdls_cli_table *t, const char *name) {
  for (size_t j = 0; j < t->ncols; j++)
    if (strcmp(t->names[j], name) == 0) return (int)j;
  return -1;
}

/* The column holding the error of column j (its name + "_err"), or -1. */
static int error_column(const ewdls_cli_table *t, size_t j) {
  char name[256];
  if (snprintf(name, sizeof name, "%s_err", t->names[j]) >= (int)sizeof name) return -1;
  return column(t, name);
}

/* Column j is the error of another column (then it is merged into that one in the table
 * format and printed in CSV/JSON only with show_errors). */
static int is_error_column(const ewdls_cli_table *t, size_t j) {
  const size_t len = strlen(t->names[j]);
  if (len <= 4 || strcmp(t->names[j] + len - 4, "_err") != 0) return 0;
  char base[256];
  if (len - 4 >= sizeof base) return 0;
  memcpy(base, t->names[j], len - 4);
  base[len - 4] = '\0';
  return column(t, base) >= 0;
}

static int printed(const ewdls_cli_table *t, size_t j) { return t->show_errors || !is_error_column(t, j); }

int ewdls_cli_table_set_units(ewdls_cli_table *t, const char *name, const char *units) {
  char ename[256];
  snprintf(ename, sizeof ename, "%s_err", name);
  for (size_t j = 0; j < t->ncols; j++)
    if (strcmp(t->names[j], name) == 0 || strcmp(t->names[j], ename) == 0) {
      char *c = copy_string(units);
      if (!c) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
      free(t->units[j]);
      t->units[j] = c;
    }
  return EWDLS_SUCCESS;
}

void ewdls_cli_table_show_errors(ewdls_cli_table *t, int show) { t->show_errors = show; }

void ewdls_cli_table_fold_constant(ewdls_cli_table *t, const char *name) {
  const int j = column(t, name);
  if (j >= 0) t->fold[j] = 1;
}

void ewdls_cli_table_hide_in_table(ewdls_cli_table *t, const char *name) {
  const int j = column(t, name);
  if (j >= 0) t->fold[j] = 2;
}

/* Column j is folded: marked, numeric, more than one row, the same value in each. */
static int folded(const ewdls_cli_table *t, size_t j) {
  if (t->fold[j] != 1 || t->nrows < 2) return 0;
  for (size_t i = 0; i < t->nrows; i++)
    if (cell_text(t, i, j) || t->data[i * t->ncols + j] != t->data[j]) return 0;
  return 1;
}

void ewdls_cli_table_set_digits(ewdls_cli_table *t, int digits) { t->digits = digits > 0 ? digits : 0; }

int ewdls_cli_table_set_meta(ewdls_cli_table *t, const char *group, const char *key, const char *value) {
  meta_entry *m = realloc(t->meta, (t->nmeta + 1) * sizeof *m);
  if (!m) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  t->meta = m;
  meta_entry e = {copy_string(group), copy_string(key), copy_string(value ? value : "")};
  if (!e.group || !e.key || !e.value) {
    free(e.group), free(e.key), free(e.value);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  }
  t->meta[t->nmeta++] = e;
  return EWDLS_SUCCESS;
}

/* CSV: quote a text cell that holds a separator, a quote or a line break (RFC 4180). */
static void csv_text(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\r\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

/* JSON string with the escapes of RFC 8259 (control characters as \u00XX). */
static void json_text(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    const unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c < 0x20) fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}

/* JSON has no NaN/inf: print null (NaN marks a value that does not exist, e.g. the Gamma
 * of a failed fit; CSV leaves such a cell empty, the table prints "-"). */
static void json_number(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.12g", v);
  else fputs("null", f);
}

/* The JSON object (format version EWDLS_CLI_JSON_VERSION): metadata groups, units of
 * every printed column that has some, the rows. */
static void print_json(const ewdls_cli_table *t, FILE *f) {
  const size_t nc = t->ncols;
  fprintf(f, "{\n  \"format_version\": %d,\n  \"units\": {", EWDLS_CLI_JSON_VERSION);
  int first = 1;
  for (size_t j = 0; j < nc; j++)
    if (printed(t, j) && t->units[j]) {
      fprintf(f, "%s", first ? "" : ", ");
      json_text(f, t->names[j]);
      fputs(": ", f);
      json_text(f, t->units[j]);
      first = 0;
    }
  fputs("},\n", f);
  for (size_t i = 0; i < t->nmeta; i++) {
    int seen = 0; /* each group once, at its first entry */
    for (size_t k = 0; k < i && !seen; k++) seen = strcmp(t->meta[k].group, t->meta[i].group) == 0;
    if (seen) continue;
    fputs("  ", f);
    json_text(f, t->meta[i].group);
    fputs(": {", f);
    first = 1;
    for (size_t k = i; k < t->nmeta; k++)
      if (strcmp(t->meta[k].group, t->meta[i].group) == 0) {
        fprintf(f, "%s", first ? "" : ", ");
        json_text(f, t->meta[k].key);
        fputs(": ", f);
        json_text(f, t->meta[k].value);
        first = 0;
      }
    fputs("},\n", f);
  }
  fputs("  \"rows\": [", f);
  for (size_t i = 0; i < t->nrows; i++) {
    fprintf(f, "%s\n    {", i ? "," : "");
    first = 1;
    for (size_t j = 0; j < nc; j++) {
      if (!printed(t, j)) continue;
      fprintf(f, "%s\"%s\": ", first ? "" : ", ", t->names[j]);
      first = 0;
      const char *x = cell_text(t, i, j);
      if (x) json_text(f, x);
      else json_number(f, t->data[i * nc + j]);
    }
    fputc('}', f);
  }
  fputs(t->nrows ? "\n  ]\n}\n" : "]\n}\n", f);
}

/* Significant digits of the table format: without an error, 7 (the old default's 10
 * trimmed to what a terminal column holds); with one, rounded at the error's second
 * significant digit (errors are stored with two, docs/database.md), but never fewer
 * than MIN_SIG nor more than MAX_SIG.  MIN_SIG: the error of a values-only query is a
 * bound from the data sets' max_abs_err (query/query_output.h), measured 9 (kd 0.1) to
 * 16000 (kd 10) times the per-point error of Gamma2 (docs/query.md "Output"); it must
 * not round away digits the per-point errors support. */
#define DEFAULT_SIG 7
#define MIN_SIG 4
#define MAX_SIG 10

/* Format value v with error e (NaN: unknown; 0: exact) into buf; with show, append
 * " ± e". */
static int format_cell(char *buf, size_t n, double v, double e, int show, int digits) {
  if (isnan(v)) return snprintf(buf, n, "-");
  int len;
  int dec = -1; /* decimals of a fixed-point value, -1: %g */
  int sig = digits > 0 ? digits : DEFAULT_SIG;
  if (digits <= 0 && isfinite(e) && e > 0 && isfinite(v) && v != 0) {
    const int d = 1 - ewdls_cli_floor_log10(e); /* (int)floor(log10(.)), the same integers */
    const int mag = ewdls_cli_floor_log10(fabs(v));
    const int want = mag + 1 + d;
    sig = want < MIN_SIG ? MIN_SIG : (want > MAX_SIG ? MAX_SIG : want);
    /* fixed point (trailing zeros are digits here) where that is a short cell */
    if (mag < sig && mag >= -4) dec = sig - 1 - mag;
  }
  /* "%.*f" / "%.*g", the same characters without printf's slow path (cli_number.h) */
  if (dec >= 0) len = ewdls_cli_format_fixed(buf, n, v, dec);
  else len = ewdls_cli_format_general(buf, n, v, sig);
  if (!show || !isfinite(e) || len < 0 || (size_t)len + 4 >= n) /* the length stored (a cut cell: strlen) */
    return len >= 0 && (size_t)len < n ? len : (int)strlen(buf);
  /* the error at the value's decimals when it shows two digits there, else %.2g */
  static const char PM[] = " ± "; /* 4 bytes of UTF-8 */
  memcpy(buf + len, PM, sizeof PM);
  len += (int)sizeof PM - 1;
  if (dec >= 0 && e * pow(10.0, dec) >= 10.0) ewdls_cli_format_fixed(buf + len, n - (size_t)len, e, dec);
  else ewdls_cli_format_general(buf + len, n - (size_t)len, e, 2);
  return (int)strlen(buf);
}

/* Display width of UTF-8 text: one column per character ("±", "⊥" are one each). */
static int display_width(const char *s) {
  int w = 0;
  for (; *s; s++) w += ((unsigned char)*s & 0xC0) != 0x80;
  return w;
}

/* Lines of the table format, built in memory and written a block of lines per fwrite (a
 * 10,000-row table has 40,000 cells and 10,000 lines, docs/query.md "Cost"). */
typedef struct {
  char *buf;
  size_t len, cap;
} line_buf;

/* Room for `more` bytes; 0 if out of memory. */
static int line_room(line_buf *l, size_t more) {
  if (l->len + more <= l->cap) return 1;
  size_t cap = l->cap ? 2 * l->cap : 256;
  while (cap < l->len + more) cap *= 2;
  char *b = realloc(l->buf, cap);
  if (!b) return 0;
  l->buf = b, l->cap = cap;
  return 1;
}

/* s (n bytes, sw columns wide) right-aligned in width columns, two spaces before unless first
 * (appended to the lines in the buffer). */
static int pad_append(line_buf *l, int first, int width, const char *s, size_t n, int sw) {
  const int pad = width - sw;
  if (!line_room(l, 2 + (pad > 0 ? (size_t)pad : 0) + n)) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  if (!first) l->buf[l->len++] = ' ', l->buf[l->len++] = ' ';
  if (pad > 0) memset(l->buf + l->len, ' ', (size_t)pad), l->len += (size_t)pad;
  memcpy(l->buf + l->len, s, n);
  l->len += n;
  return EWDLS_SUCCESS;
}

/* Lines are written once LINE_BLOCK bytes of them are in the buffer (and at the end): the
 * stdio calls and their locking per line cost more than the copy (docs/query.md "Cost"). */
#define LINE_BLOCK 65536

/* End the line with its newline; write the buffer when it holds a block, or when last. */
static int line_end(line_buf *l, FILE *f, int last) {
  if (!line_room(l, 1)) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  l->buf[l->len++] = '\n';
  if (last || l->len >= LINE_BLOCK) fwrite(l->buf, 1, l->len, f), l->len = 0;
  return EWDLS_SUCCESS;
}

/* The formatted cells of the table format, kept from the pass that measures the widths to
 * the pass that prints them (each cell formatted once): one pool of strings, and per printed
 * cell its offset, length and display width. */
typedef struct {
  size_t off, len;
  int width;
} cell_ref;
typedef struct {
  char *pool;
  size_t used, cap;
  cell_ref *at; /* nrows x (printed columns) */
} cell_store;

static int store_cell(cell_store *c, size_t k, const char *s, size_t len, int width) {
  if (c->used + len > c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 4096;
    while (cap < c->used + len) cap *= 2;
    char *p = realloc(c->pool, cap);
    if (!p) return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
    c->pool = p, c->cap = cap;
  }
  memcpy(c->pool + c->used, s, len);
  c->at[k] = (cell_ref){c->used, len, width};
  c->used += len;
  return EWDLS_SUCCESS;
}

/* Longest cell of the table format: a file path (PATH_MAX on Linux) with room to spare. */
#define CELL 4200

/* The table format: one column per printed quantity, its error merged as "v ± e"
 * (show_errors) or used only for the rounding; headers "name [units]". */
static int print_table(const ewdls_cli_table *t, FILE *f) {
  const size_t nc = t->ncols;
  int *w = calloc(nc ? nc : 1, sizeof *w), *ecol = calloc(nc ? nc : 1, sizeof *ecol);
  char(*head)[CELL] = calloc(nc ? nc : 1, sizeof *head);
  if (!w || !ecol || !head) {
    free(w), free(ecol), free(head);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table");
  }
  for (size_t j = 0; j < nc; j++) {
    ecol[j] = is_error_column(t, j) || folded(t, j) || t->fold[j] == 2 ? -2 : error_column(t, j); /* -2: not a column */
    if (t->units[j] && strcmp(t->units[j], "1") != 0) snprintf(head[j], CELL, "%s [%s]", t->names[j], t->units[j]);
    else snprintf(head[j], CELL, "%s", t->names[j]);
    w[j] = display_width(head[j]);
  }
  char cell[CELL];
  /* the folded columns: one line "name = value [units], ..." above the table */
  int nfold = 0;
  for (size_t j = 0; j < nc; j++)
    if (folded(t, j)) {
      const int e = error_column(t, j);
      format_cell(cell, sizeof cell, t->data[j], e >= 0 ? t->data[e] : NAN, t->show_errors && e >= 0, t->digits);
      const int unit = t->units[j] && strcmp(t->units[j], "1") != 0;
      fprintf(f, "%s%s = %s%s%s", nfold++ ? ", " : "", t->names[j], cell, unit ? " " : "", unit ? t->units[j] : "");
    }
  if (nfold) fputc('\n', f);
  /* every cell formatted once, its width measured; then the header and the rows printed */
  size_t np = 0; /* printed columns */
  for (size_t j = 0; j < nc; j++) np += ecol[j] != -2;
  cell_store cs = {NULL, 0, 0, t->nrows && np ? malloc(t->nrows * np * sizeof *cs.at) : NULL};
  int s = t->nrows && np && !cs.at ? ewdls_status_set(EWDLS_ENOMEM, "out of memory for output table") : EWDLS_SUCCESS;
  for (size_t i = 0, k = 0; i < t->nrows && !s; i++)
    for (size_t j = 0; j < nc && !s; j++) {
      if (ecol[j] == -2) continue;
      const char *x = cell_text(t, i, j);
      size_t len;
      if (x) snprintf(cell, sizeof cell, "%s", x), len = strlen(cell);
      else
        len = (size_t)format_cell(cell, sizeof cell, t->data[i * nc + j],
                                  ecol[j] >= 0 ? t->data[i * nc + (size_t)ecol[j]] : NAN, t->show_errors && ecol[j] >= 0,
                                  t->digits);
      const int cw = display_width(cell);
      if (cw > w[j]) w[j] = cw;
      s = store_cell(&cs, k++, cell, len, cw);
    }
  line_buf line = {NULL, 0, 0};
  for (size_t i = 0; i <= t->nrows && !s; i++) { /* i = 0: the header, then the rows */
    int first = 1;
    for (size_t j = 0, jp = 0; j < nc && !s; j++) {
      if (ecol[j] == -2) continue;
      if (i) {
        const cell_ref *c = &cs.at[(i - 1) * np + jp++];
        s = pad_append(&line, first, w[j], cs.pool + c->off, c->len, c->width);
      } else {
        s = pad_append(&line, first, w[j], head[j], strlen(head[j]), display_width(head[j]));
      }
      first = 0;
    }
    if (!s) s = line_end(&line, f, i == t->nrows);
  }
  free(line.buf);
  free(cs.pool), free(cs.at);
  free(w), free(ecol), free(head);
  return s;
}

int ewdls_cli_table_print(const ewdls_cli_table *t, FILE *f, ewdls_format fmt) {
  const size_t nc = t->ncols;
  int s = EWDLS_SUCCESS;
  if (fmt == EWDLS_FORMAT_CSV) {
    int first = 1;
    for (size_t j = 0; j < nc; j++)
      if (printed(t, j)) fprintf(f, "%s%s", first ? "" : ",", t->names[j]), first = 0;
    fputc('\n', f);
    for (size_t i = 0; i < t->nrows; i++) {
      first = 1;
      for (size_t j = 0; j < nc; j++) {
        if (!printed(t, j)) continue;
        const char *x = cell_text(t, i, j);
        const double v = t->data[i * nc + j];
        if (!first) fputc(',', f);
        first = 0;
        if (x) csv_text(f, x);
        else if (!isnan(v)) fprintf(f, "%.12g", v);
      }
      fputc('\n', f);
    }
  } else if (fmt == EWDLS_FORMAT_JSON) {
    print_json(t, f);
  } else {
    s = print_table(t, f);
  }
  if (s) return s;
  return (fflush(f) == 0 && !ferror(f)) ? EWDLS_SUCCESS
                                        : ewdls_status_set(EWDLS_EIO, "cannot write output");
}
