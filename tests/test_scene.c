/* test_scene.c: the pieces `ewdls-query scene` chains, on a SYNTHETIC database whose
 * Gamma is known in closed form, and the back-reflection identities.
 *
 * The synthetic database (written here; `test_scene --make-db FILE [shipped]` writes it
 * for tests/cli/scene.sh and tests/bench/bench_query.sh) has /g2 and /h2 groups in the layout of ewdls_gamma.h with
 * values that the interpolants reproduce exactly (constants, and low polynomials in
 * ln kd, Q_perp d, Q_par d, divided by S1 = exp(-kd/2) as the plans are, ewdls_gamma.h):
 *   G2_par = SYN_G2_PAR, G2_perp = SYN_G2_PERP (constants, units D0),
 *   H_par/S1 = -0.3 + 0.04 qpar, H_perp/S1 = -0.2 + 0.01 qperp^2,
 *   H_I/S1 = 0.02 qpar, H_R/S1 = 0.03 qperp qpar (odd in qperp, as H_R is),
 *   S2_dist/S1 = -0.5 + 0.05 qpar + 0.1 ln kd,
 * every error SYN_ERR.  These are NOT physical values: the database exercises the
 * plumbing from laboratory units to Gamma.  Gamma2 then follows from ewdls_gamma.h:
 *   Gamma2 = qpar^2 [G2_par + H_par/S1 - G1_par S2_dist/S1]
 *          + (kd^2/4 + qperp^2) [G2_perp + H_perp/S1 - G1_perp S2_dist/S1]
 *          - (kd/2) qpar H_I/S1 + qpar qperp H_R/S1,
 * with G1 computed directly (ewdls_average_g1), as the library does.
 */
#define _POSIX_C_SOURCE 200809L

#include "ewdls_average.h"
#include "ewdls_db.h"
#include "ewdls_experiment.h"
#include "ewdls_gamma.h"
#include "ewdls_status.h"
#include "ewdls_test.h"

#include <string.h>
#include <unistd.h>

#define SYN_G2_PAR (-1.5)
#define SYN_G2_PERP (-1.2)
#define SYN_ERR 1e-6

/* Grids.  Default: kd log-spaced 0.5 .. 8 (covers the lab scene of tests/cli/scene.sh,
 * kd ~ 3), Q_perp d 0 .. 3 step 0.25, Q_par d 0.2 .. 6 step 0.2.  "shipped": the /h2
 * grid of the built-in scene "all" (gen/scene.h: kd 0.1 .. 10, 10 per decade, Q_perp d
 * 0 .. 10 step 0.2, Q_par d 0.2 .. 20 step 0.1), for load-time benchmarks
 * (tests/bench/bench_query.sh). */
typedef struct {
  int nk, np, nq;
  double kd0, kd_step_log10, dqz, dqp;
} syn_grid;
static const syn_grid GRID_TEST = {9, 13, 30, 0.5, 0.150514997831990598, 0.25, 0.2}; /* log10(2)/2 */
static const syn_grid GRID_SHIPPED = {21, 51, 199, 0.1, 0.1, 0.2, 0.1};

static double syn_hpar(double kd, double qp, double qz) { return (void)kd, (void)qz, -0.3 + 0.04 * qp; }
static double syn_hperp(double kd, double qp, double qz) { return (void)kd, (void)qp, -0.2 + 0.01 * qz * qz; }
static double syn_hi(double kd, double qp, double qz) { return (void)kd, (void)qz, 0.02 * qp; }
static double syn_hr(double kd, double qp, double qz) { return (void)kd, 0.03 * qz * qp; }
static double syn_s2(double kd, double qp, double qz) { return (void)qz, -0.5 + 0.05 * qp + 0.1 * log(kd); }

static int write_synthetic(const char *path, const syn_grid *gr) {
  const int nk = gr->nk, np = gr->np, nq = gr->nq;
  static const char *const names[5] = {"/h2/H_par", "/h2/H_perp", "/h2/H_I", "/h2/H_R", "/h2/S2_dist"};
  static const char *const units[5] = {"mu0", "mu0", "mu0", "mu0", "1"};
  double (*const fn[5])(double, double, double) = {syn_hpar, syn_hperp, syn_hi, syn_hr, syn_s2};
  const size_t n3 = (size_t)nk * np * nq, d1[1] = {(size_t)nk}, d3[3] = {(size_t)nk, (size_t)np, (size_t)nq};
  const char *ax1[1] = {"/g2/kd"}, *ax3[3] = {"/h2/kd", "/h2/qperp", "/h2/qpar"};
  double *v = malloc(n3 * sizeof *v), *e = malloc(n3 * sizeof *e), *kd = malloc(nk * sizeof *kd);
  double *g2p = malloc(nk * sizeof *g2p), *g2z = malloc(nk * sizeof *g2z), *qz = malloc(np * sizeof *qz);
  double *qp = malloc(nq * sizeof *qp);
  ewdls_db_writer *w = NULL;
  int s = (v && e && kd && g2p && g2z && qz && qp) ? ewdls_db_writer_alloc(path, &w) : EWDLS_ENOMEM;
  for (int i = 0; !s && i < nk; i++)
    kd[i] = gr->kd0 * pow(10.0, gr->kd_step_log10 * i), g2p[i] = SYN_G2_PAR, g2z[i] = SYN_G2_PERP;
  for (int i = 0; !s && i < np; i++) qz[i] = gr->dqz * i;
  for (int i = 0; !s && i < nq; i++) qp[i] = gr->dqp * (i + 1);
  for (size_t k = 0; !s && k < n3; k++) e[k] = SYN_ERR;
  if (!s) s = ewdls_db_writer_set_provenance(w, "test_scene", "0", "synthetic", "{\"synthetic\": true}");
  if (!s) s = ewdls_db_writer_put_axis(w, "/g2/kd", nk, kd, "1", "kappa d");
  if (!s) s = ewdls_db_writer_put(w, "/g2/G2_par", 1, d1, ax1, g2p, e, "D0", "synthetic G2_par");
  if (!s) s = ewdls_db_writer_put(w, "/g2/G2_perp", 1, d1, ax1, g2z, e, "D0", "synthetic G2_perp");
  if (!s) s = ewdls_db_writer_put_axis(w, "/h2/kd", nk, kd, "1", "kappa d");
  if (!s) s = ewdls_db_writer_put_axis(w, "/h2/qperp", np, qz, "1", "Q_perp d");
  if (!s) s = ewdls_db_writer_put_axis(w, "/h2/qpar", nq, qp, "1", "Q_par d");
  for (int q = 0; q < 5 && !s; q++) {
    for (int a = 0; a < nk; a++)
      for (int b = 0; b < np; b++)
        for (int c = 0; c < nq; c++) /* times S1 = exp(-kd/2) (THEORY.md §3) */
          v[((size_t)a * np + b) * nq + c] = fn[q](kd[a], qp[c], qz[b]) * exp(-0.5 * kd[a]);
    s = ewdls_db_writer_put(w, names[q], 3, d3, ax3, v, e, units[q], "synthetic test data");
  }
  if (!s) s = ewdls_db_writer_commit(w);
  ewdls_db_writer_free(w);
  free(v), free(e), free(kd), free(g2p), free(g2z), free(qz), free(qp);
  return s;
}

/* Gamma2 of the synthetic database in closed form (header comment). */
static double syn_gamma2(double kd, double qp, double qz, double g1par, double g1perp) {
  const double s2 = syn_s2(kd, qp, qz);
  return qp * qp * (SYN_G2_PAR + syn_hpar(kd, qp, qz) - g1par * s2) +
         (kd * kd / 4 + qz * qz) * (SYN_G2_PERP + syn_hperp(kd, qp, qz) - g1perp * s2) -
         0.5 * kd * qp * syn_hi(kd, qp, qz) + qp * qz * syn_hr(kd, qp, qz);
}

static void test_synthetic(const char *path) {
  ewdls_db *db = NULL;
  ewdls_gamma_table *t = NULL;
  int s = ewdls_db_open(path, &db);
  if (!s) s = ewdls_gamma_table_load(db, EWDLS_GAMMA_ALL, &t);
  EWDLS_CHECK(s == 0, "synthetic database loads: %s", ewdls_status_message());
  ewdls_average_workspace *w = ewdls_average_workspace_alloc();
  /* off-node points inside the grids, and the lab scene of tests/cli/scene.sh */
  const double pts[][3] = {{3.026, 1.9, 0.7}, {0.77, 0.3, 0.0}, {6.5, 5.55, 2.9}, {1.0, 3.3, 1.6}};
  for (size_t i = 0; t && w && i < sizeof pts / sizeof *pts; i++) {
    const double kd = pts[i][0], qp = pts[i][1], qz = pts[i][2], phi = 0.1;
    ewdls_result g1par, g1perp;
    ewdls_gamma_parts g;
    EWDLS_CHECK(ewdls_average_g1(kd, w, &g1perp, &g1par) == 0, "G1");
    EWDLS_CHECK(ewdls_gamma_eval(t, kd, qp, qz, phi, &g) == 0, "eval: %s", ewdls_status_message());
    const double w1 = qp * qp, w2 = kd * kd / 4 + qz * qz;
    const double want1 = w1 * g1par.val + w2 * g1perp.val, want2 = syn_gamma2(kd, qp, qz, g1par.val, g1perp.val);
    /* tolerance: the error the library reports (stored SYN_ERR propagated, G1's 1e-10,
     * interpolation estimates of exactly reproduced polynomials) */
    EWDLS_CHECK_ABS(g.gamma1.val, want1, g.gamma1.err + 1e-12, "Gamma1 (synthetic)");
    EWDLS_CHECK_ABS(g.gamma2.val, want2, g.gamma2.err + 1e-12, "Gamma2 (synthetic)");
    EWDLS_CHECK_ABS(g.gamma.val, want1 + phi * want2, g.gamma.err + 1e-12, "Gamma (synthetic)");
    EWDLS_CHECK(g.gamma2.err < 1e-3 * (1 + fabs(want2)), "Gamma2 error %g small", g.gamma2.err);
  }
  ewdls_average_workspace_free(w);
  ewdls_gamma_table_free(t);
  ewdls_db_close(db);
}

/* THEORY.md §6 back-reflection: R = 0 gives the primary Gamma; theta = 90 deg gives
 * theta_R = theta, the same Q, so the mixture is the identity for any R. */
static void test_backreflection(void) {
  const double pi = 3.14159265358979323846, lambda = 632.8e-9, n2 = 1.33, ar = 10 * pi / 180;
  double g = 0;
  EWDLS_CHECK(ewdls_experiment_backreflection(0.3, 17.25, 0.0, 0.9, 40.0, &g) == 0 && g == 17.25, "R = 0: %g", g);
  double qp, qz, qpr, qzr;
  EWDLS_CHECK(ewdls_experiment_q(lambda, n2, pi / 2, ar, &qp, &qz) == 0 &&
                  ewdls_experiment_q(lambda, n2, pi - pi / 2, ar, &qpr, &qzr) == 0 && qp == qpr && qz == qzr,
              "theta = 90 deg: Q_R = Q_P");
  double pp, pr;
  EWDLS_CHECK(ewdls_experiment_form_factor(3.0, qp * 2e-7, qz * 2e-7, &pp) == 0 &&
                  ewdls_experiment_form_factor(3.0, qpr * 2e-7, qzr * 2e-7, &pr) == 0 && pp == pr,
              "theta = 90 deg: P_R = P_P");
  EWDLS_CHECK(ewdls_experiment_backreflection(pp, 21.5, 0.072, pr, 21.5, &g) == 0, "mix");
  EWDLS_CHECK_REL(g, 21.5, 4e-16, "theta = 90 deg: identity (one rounding of a weighted mean)");
  /* weights: R = 1 and equal P give the plain mean */
  EWDLS_CHECK(ewdls_experiment_backreflection(0.5, 10.0, 1.0, 0.5, 20.0, &g) == 0 && g == 15.0, "R = 1: mean");
}

int main(int argc, char **argv) {
  ewdls_status_init();
  if ((argc == 3 || (argc == 4 && strcmp(argv[3], "shipped") == 0)) && strcmp(argv[1], "--make-db") == 0) {
    const int s = write_synthetic(argv[2], argc == 4 ? &GRID_SHIPPED : &GRID_TEST);
    if (s) fprintf(stderr, "test_scene --make-db %s: %s\n", argv[2], ewdls_status_message());
    return s ? EXIT_FAILURE : EXIT_SUCCESS;
  }
  char path[64];
  snprintf(path, sizeof path, "/tmp/ewdls_test_scene.%ld.h5", (long)getpid());
  EWDLS_CHECK(write_synthetic(path, &GRID_TEST) == 0, "write synthetic database: %s", ewdls_status_message());
  test_synthetic(path);
  test_backreflection();
  unlink(path);
  return ewdls_test_finish();
}
