/* bench_accuracy.c: error against run time of the generator's accuracy presets
 * (generator issue, docs/accuracy.md).  Reads databases built by
 * tests/bench/bench_accuracy.sh and prints, for G2 at kd = 0.2, 1, 5 and for H2_dist/S1
 * at five (kd, Q_par d, Q_perp d) points, each preset's value, its stored error
 * estimate and its actual error against the last (highest) preset, with the run time
 * given; writes the picture error vs time (log-log) with src/plot.
 *
 * usage: bench_accuracy OUT.svg|- NAME=SECONDS=FILE... (G2 databases, highest last)
 *        [-- NAME=SECONDS=FILE... (H2 databases, highest last)]
 * Without arguments: prints the usage and exits 0 (so `make bench` can run it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ewdls_db.h"
#include "ewdls_gamma.h"
#include "ewdls_plot.h"

#define MAXP 8
static const double G2_KD[3] = {0.2, 1.0, 5.0}; /* the G2 points */

typedef struct {
  char name[32];
  double sec;
  ewdls_gamma_table *t;
} run;

static int parse(const char *arg, run *r, unsigned what) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", arg);
  char *a = strchr(buf, '='), *b = a ? strchr(a + 1, '=') : NULL;
  if (!a || !b) return fprintf(stderr, "bench_accuracy: '%s' is not NAME=SECONDS=FILE\n", arg), 1;
  *a = *b = 0;
  snprintf(r->name, sizeof r->name, "%s", buf);
  r->sec = atof(a + 1);
  ewdls_db *db = NULL;
  if (ewdls_db_open(b + 1, &db) || ewdls_gamma_table_load(db, what, &r->t)) {
    fprintf(stderr, "bench_accuracy: %s: %s\n", b + 1, ewdls_status_message());
    ewdls_db_close(db);
    return 1;
  }
  ewdls_db_close(db);
  return 0;
}

int main(int argc, char **argv) {
  ewdls_status_init();
  if (argc < 3) {
    printf("usage: bench_accuracy OUT.svg|- NAME=SECONDS=FILE... [-- NAME=SECONDS=FILE...]\n"
           "(run tests/bench/bench_accuracy.sh, which builds the databases)\n");
    return 0;
  }
  run g[MAXP], h[MAXP];
  int ng = 0, nh = 0, i = 2;
  for (; i < argc && strcmp(argv[i], "--") != 0 && ng < MAXP; i++)
    if (parse(argv[i], &g[ng++], EWDLS_GAMMA_SELF)) return 1;
  for (i++; i < argc && nh < MAXP; i++)
    if (parse(argv[i], &h[nh++], EWDLS_GAMMA_DIST)) return 1;
  static double ex[2 * MAXP][MAXP], ey[2 * MAXP][MAXP];
  static char labels[2 * MAXP][64];
  ewdls_plot_series ser[2 * MAXP];
  int ns = 0;
  if (ng) {
    printf("G2 (D0 per phi): value, stored error estimate, actual error against '%s'\n", g[ng - 1].name);
    printf("%-10s %9s", "preset", "time_s");
    for (int k = 0; k < 3; k++) printf("   G2_perp(%g)     est      err   G2_par(%g)      est      err", G2_KD[k], G2_KD[k]);
    printf("\n");
    ewdls_gamma_self ref[3];
    for (int k = 0; k < 3; k++)
      if (ewdls_gamma_eval_self(g[ng - 1].t, G2_KD[k], &ref[k])) return fprintf(stderr, "%s\n", ewdls_status_message()), 1;
    for (int c = 0; c < 6; c++) {
      snprintf(labels[ns], sizeof labels[ns], "G2%s kd = %g", c % 2 ? "∥" : "⊥", G2_KD[c / 2]);
      ser[ns] = (ewdls_plot_series){labels[ns], 0, ex[ns], ey[ns], 0};
      ns++;
    }
    for (int p = 0; p < ng; p++) {
      printf("%-10s %9.1f", g[p].name, g[p].sec);
      for (int k = 0; k < 3; k++) {
        ewdls_gamma_self v;
        if (ewdls_gamma_eval_self(g[p].t, G2_KD[k], &v)) return fprintf(stderr, "%s\n", ewdls_status_message()), 1;
        const double e1 = fabs(v.g2_perp.val - ref[k].g2_perp.val), e2 = fabs(v.g2_par.val - ref[k].g2_par.val);
        printf("  %10.6f %8.1e %8.1e  %10.6f %8.1e %8.1e", v.g2_perp.val, v.g2_perp.err, e1, v.g2_par.val,
               v.g2_par.err, e2);
        if (p < ng - 1) { /* the reference has no actual error to plot */
          for (int c = 0; c < 2; c++) {
            ewdls_plot_series *s = &ser[2 * k + c];
            ex[2 * k + c][s->n] = g[p].sec;
            ey[2 * k + c][s->n] = fmax(c ? e2 : e1, 1e-12);
            s->n++;
          }
        }
      }
      printf("\n");
    }
  }
  if (nh) {
    /* The H2 points: from the near-bulk to the near-wall kd, small to large Q (all inside
     * the /h2 grid of the shipped scene).  Printed: the S1-scaled distinct parts that
     * enter Gamma2 (docs/derivations/gamma.md), H_c/S1. */
    static const double P[5][3] = {{0.2, 1.0, 0.0}, {1.0, 2.0, 3.0}, {2.6, 5.0, 3.0}, {5.0, 10.0, 0.0}, {10.0, 20.0, 10.0}};
    printf("\nH2_dist/S1 (mu0 per phi): value, stored error estimate, actual error against '%s'\n", h[nh - 1].name);
    printf("%-10s %9s %5s %5s %5s %11s %8s %8s %11s %8s %8s %11s %8s %8s\n", "preset", "time_s", "kd", "qpar",
           "qperp", "H_par/S1", "est", "err", "H_perp/S1", "est", "err", "H_I/S1", "est", "err");
    /* Only G2 is drawn: with two H2 presets each point would be a single marker. */
    for (int p = 0; p < nh; p++)
      for (int j = 0; j < 5; j++) {
        ewdls_gamma_dist r, v;
        if (ewdls_gamma_eval_dist(h[nh - 1].t, P[j][0], P[j][1], P[j][2], &r) ||
            ewdls_gamma_eval_dist(h[p].t, P[j][0], P[j][1], P[j][2], &v))
          return fprintf(stderr, "%s\n", ewdls_status_message()), 1;
        const double is1 = exp(0.5 * P[j][0]); /* 1/S1 = e^{kappa a} */
        const ewdls_result *vc[3] = {&v.h_par, &v.h_perp, &v.h_i}, *rc[3] = {&r.h_par, &r.h_perp, &r.h_i};
        printf("%-10s %9.1f %5g %5g %5g", h[p].name, h[p].sec, P[j][0], P[j][1], P[j][2]);
        for (int c = 0; c < 3; c++)
          printf(" %11.6f %8.1e %8.1e", vc[c]->val * is1, vc[c]->err * is1, fabs(vc[c]->val - rc[c]->val) * is1);
        printf("\n");
      }
  }
  int keep = 0;
  for (int s = 0; s < ns; s++)
    if (ser[s].n) ser[keep++] = ser[s];
  if (strcmp(argv[1], "-") != 0 && keep) {
    ewdls_plot_spec spec = {"G⁽²⁾ error against the high preset (Table 1 scene, 2 cores)",
                            "wall time (s)", "|G⁽²⁾ − G⁽²⁾(high)| (D₀ per φ)", (size_t)keep, ser,
                            0, NULL, 0, 0.0, 1, 1, 0, 0};
    if (ewdls_plot_write(argv[1], &spec)) return fprintf(stderr, "%s\n", ewdls_status_message()), 1;
    fprintf(stderr, "bench_accuracy: wrote %s\n", argv[1]);
  }
  for (int p = 0; p < ng; p++) ewdls_gamma_table_free(g[p].t);
  for (int p = 0; p < nh; p++) ewdls_gamma_table_free(h[p].t);
  return 0;
}
