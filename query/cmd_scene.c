/* cmd_scene.c: `ewdls-query scene`: an EWDLS experiment in laboratory units -> kd,
 * Q_par d, Q_perp d, D0 and the first cumulant Gamma = Gamma1 + phi Gamma2 in 1/s.
 *
 * Laboratory side (THEORY.md §6, derived in docs/derivations/experiment.md):
 *   kappa/2 = (2 pi/lambda0) sqrt((n1 sin alpha_i)^2 - n2^2)                    (eq. 1)
 *   Q_par = (2 pi n2/lambda0) sqrt(1 + cos^2 alpha_r - 2 cos theta cos alpha_r),
 *   Q_perp = (2 pi n2/lambda0) sin alpha_r                                     (eq. 2)
 *   (the incident in-plane wave number k0 n2 as THEORY.md writes it; the open point
 *   of docs/derivations/experiment.md §2),
 *   D0 = k_B T/(6 pi eta a) [m^2/s] (eq. 3), Gamma [1/s] = Gamma [D0/d^2] D0/d^2 (eq. 4).
 * Gamma in D0/d^2 from the database (src/gamma, ewdls_gamma_eval: G1 direct, G2 from
 * /g2, the distinct parts from /h2).  With --reflectance R the back-reflected wave
 * (theta_R = 180 deg - theta, same Q_perp and kappa) is mixed in (eq. 8):
 *   Gamma = [P(Q_P) Gamma_P + R P(Q_R) Gamma_R]/[P(Q_P) + R P(Q_R)],
 * P the evanescent form factor (eq. 5).  Its error: the weights sum to 1, so
 * err = w_P err_P + w_R err_R (P itself is exact to rounding, ~1e-13). */
#include <math.h>
#include <stdlib.h>

#include "ewdls_experiment.h"
#include "ewdls_gamma.h"
#include "query_common.h"

static const char PROG[] = "ewdls-query scene";

/* Unit conversions of the options (SI prefixes): nm -> m, mPa s -> Pa s, deg -> rad. */
#define NM 1e-9
#define MPAS 1e-3
#define DEG (3.14159265358979323846 / 180.0)
/* Columns: the fixed ones, then (with R) the back-reflection ones, then errors. */
static const char *const COLS[] = {"theta", "alpha_r", "phi", "kd", "qpar", "qperp", "D0", "Gamma1", "Gamma2", "Gamma",
                                   "Gamma1_s", "Gamma2_s", "Gamma_s"};
static const char *const COLS_R[] = {"qpar_R", "P_P", "P_R", "Gamma_R", "Gamma_bc", "Gamma_bc_s"};
static const char *const COLS_ERR[] = {"Gamma1_err", "Gamma2_err", "Gamma_err", "Gamma_s_err"};
static const char *const COLS_R_ERR[] = {"Gamma_bc_err", "Gamma_bc_s_err"};
enum { NC = 13, NC_R = 6, NC_ERR = 4, NC_R_ERR = 2, NC_MAX = NC + NC_R + NC_ERR + NC_R_ERR };

/* A required number > 0 (hi: upper bound, inclusive, or INFINITY). */
static int positive(const ewdls_cli_option *opts, size_t nopts, const char *name, double hi, double *v) {
  char flag[32];
  snprintf(flag, sizeof flag, "--%s", name);
  const char *text = ewdls_cli_value(opts, nopts, name);
  if (!text) return ewdls_status_set(EWDLS_EINVAL, "%s: required", flag);
  int s = ewdls_cli_parse_bounded(flag, text, 0.0, hi, 0, v);
  if (!s && !(*v > 0)) s = ewdls_status_set(EWDLS_EINVAL, "%s: %g must be positive", flag, *v);
  return s;
}

/* Prefix the current message with the option it belongs to. */
static int blame(const char *flag, int s) {
  char msg[512];
  snprintf(msg, sizeof msg, "%s", ewdls_status_message());
  return ewdls_status_set(s == EWDLS_ERANGE ? EWDLS_ERANGE : EWDLS_EINVAL, "%s: %s", flag, msg);
}

/* What a grid limit names: the option, the dimensionless quantity and what sets it
 * (query_gamma_check adds the value and the stored range). */
static const char KD_LIMIT[] =
    "--alpha-i: kd = 2 kappa a (set by --lambda, --n-glass, --n-solvent, --alpha-i, --radius)";
static const char QPAR_LIMIT[] = "--theta: qpar = Q_par d";
static const char QPAR_R_LIMIT[] = "--theta: qpar_R = Q_par d of the reflected wave (theta_R = 180 - theta)";
static const char QPERP_LIMIT[] = "--alpha-r: qperp = Q_perp d";

/* Dimensionless Q of a detector at (theta, alpha_r) [rad], lengths in d = 2a. */
static int scattering_vector(double lambda, double n2, double theta, double alpha_r, double d, double *qpar,
                             double *qperp) {
  double qp, qz;
  int s = ewdls_experiment_q(lambda, n2, theta, alpha_r, &qp, &qz);
  if (s) return s;
  *qpar = qp * d, *qperp = qz * d;
  return EWDLS_SUCCESS;
}

int query_cmd_scene(int argc, char **argv) {
  ewdls_cli_option opts[] = {
      {"lambda", 1, "NM", "vacuum wavelength of the laser, nm", NULL},
      {"n-glass", 1, "N1", "refractive index of the glass (lens) n1", NULL},
      {"n-solvent", 1, "N2", "refractive index of the solvent n2 (< n1)", NULL},
      {"alpha-i", 1, "DEG", "angle of incidence in the glass, degrees from the normal (n1 sin > n2)", NULL},
      {"theta", 1, "LIST", "in-plane detector angle(s), degrees in [0, 180]", NULL},
      {"alpha-r", 1, "LIST", "detector elevation(s) above the wall, degrees in [0, 90]", NULL},
      {"radius", 1, "NM", "sphere radius a, nm", NULL},
      {"temperature", 1, "K", "temperature, K", NULL},
      {"viscosity", 1, "MPAS", "solvent viscosity, mPa s", NULL},
      {"phi", 1, "LIST", "volume fractions, 0 <= phi < 0.5 (warning above 0.25)", NULL},
      {"reflectance", 1, "R", "lens-exit reflectance R in [0, 1]: add the back-reflection correction", NULL},
      EWDLS_CLI_OPT_ERRORS,
      EWDLS_CLI_OPT_FORMAT,
      QUERY_OPT_DB,
  };
  const size_t nopts = sizeof opts / sizeof *opts;
  int s, errors, rc = 0;
  ewdls_format fmt;
  {
    const int r = ewdls_cli_begin(
        argc, argv, PROG, opts, nopts,
        "ewdls-query scene --lambda NM --n-glass N1 --n-solvent N2 --alpha-i DEG --theta LIST\n"
        "       --alpha-r LIST --radius NM --temperature K --viscosity MPAS --phi LIST\n"
        "       [--reflectance R] [--errors] [--format FMT] [--db FILE]",
        "An EWDLS experiment in laboratory units: kd, qpar = Q_par d, qperp = Q_perp d\n"
        "(THEORY.md §6 with the in-plane wave number k0 n2), D0 = kT/(6 pi eta a) in\n"
        "m^2/s, Gamma1, Gamma2 (per unit phi) and Gamma = Gamma1 + phi Gamma2 in D0/d^2\n"
        "and, columns *_s, in 1/s.  One row per (theta, alpha_r, phi) (angles in\n"
        "degrees, phi innermost).  With --reflectance: qpar_R at theta_R = 180 - theta, the form\n"
        "factors P_P, P_R, Gamma_R (D0/d^2) and the back-reflection-corrected Gamma_bc\n"
        "(D0/d^2) and Gamma_bc_s (1/s).  Errors (--errors): the tables' error estimates;\n"
        "the O(phi^2) truncation is not included.");
    if (r >= 0) return r;
  }
  double lambda, n1, n2, alpha_i, radius, temp, visc, refl = 0.0, phi_max = 0.0;
  double *theta = NULL, *alpha_r = NULL, *phi = NULL;
  size_t nth = 0, nar = 0, nphi = 0;
  ewdls_db *db = NULL;
  ewdls_gamma_table *gt = NULL;
  ewdls_cli_table *t = NULL;
  if ((s = query_output_options(opts, nopts, &fmt, &errors))) goto fail;
  if ((s = positive(opts, nopts, "lambda", INFINITY, &lambda)) || (s = positive(opts, nopts, "n-glass", INFINITY, &n1)) ||
      (s = positive(opts, nopts, "n-solvent", INFINITY, &n2)) ||
      (s = positive(opts, nopts, "alpha-i", 90.0, &alpha_i)) || (s = positive(opts, nopts, "radius", INFINITY, &radius)) ||
      (s = positive(opts, nopts, "temperature", INFINITY, &temp)) ||
      (s = positive(opts, nopts, "viscosity", INFINITY, &visc)))
    goto fail;
  if ((s = query_phi_list(ewdls_cli_value(opts, nopts, "phi"), &phi, &nphi, &phi_max))) goto fail;
  const int with_r = ewdls_cli_value(opts, nopts, "reflectance") != NULL;
  if (with_r && (s = ewdls_cli_parse_bounded("--reflectance", ewdls_cli_value(opts, nopts, "reflectance"), 0.0, 1.0, 0,
                                             &refl)))
    goto fail;
  const char *lists[2] = {"theta", "alpha-r"};
  double **vals[2] = {&theta, &alpha_r}, hi[2] = {180.0, 90.0};
  size_t *nv[2] = {&nth, &nar};
  for (int k = 0; k < 2; k++) {
    char flag[16];
    snprintf(flag, sizeof flag, "--%s", lists[k]);
    if (!ewdls_cli_value(opts, nopts, lists[k])) {
      s = ewdls_status_set(EWDLS_EINVAL, "%s: required", flag);
      goto fail;
    }
    if ((s = ewdls_cli_parse_list(flag, ewdls_cli_value(opts, nopts, lists[k]), 0.0, vals[k], nv[k]))) goto fail;
    for (size_t i = 0; i < *nv[k]; i++)
      if ((*vals[k])[i] > hi[k]) {
        s = ewdls_status_set(EWDLS_EINVAL, "%s: %g above %g degrees", flag, (*vals[k])[i], hi[k]);
        goto fail;
      }
  }
  /* laboratory -> dimensionless (lengths in d = 2a) */
  const double a = radius * NM, d = 2.0 * a;
  double kappa, d0;
  if (!(n1 > n2)) {
    s = ewdls_status_set(EWDLS_EINVAL, "--n-glass: %g must exceed --n-solvent %g (no total internal reflection)", n1, n2);
    goto fail;
  }
  if ((s = ewdls_experiment_kappa(lambda * NM, n1, n2, alpha_i * DEG, &kappa))) {
    s = blame("--alpha-i", s);
    goto fail;
  }
  if ((s = ewdls_experiment_d0(temp, visc * MPAS, a, &d0))) goto fail;
  const double kd = kappa * d;
  if ((s = query_open_db(ewdls_cli_value(opts, nopts, "db"), &db))) goto fail;
  if ((s = query_gamma_load(db, EWDLS_GAMMA_ALL | (errors ? 0u : EWDLS_GAMMA_VALUES_ONLY), &gt))) goto fail;
  /* kd inside both stored kd axes (/g2 and /h2); named after the incidence angle, the
   * usual knob */
  if ((s = query_gamma_check(gt, -1, KD_LIMIT, &kd, 1)) || (s = query_gamma_check(gt, 0, KD_LIMIT, &kd, 1))) goto fail;
  const char *names[NC_MAX];
  size_t nc = 0;
  for (int i = 0; i < NC; i++) names[nc++] = COLS[i];
  for (int i = 0; with_r && i < NC_R; i++) names[nc++] = COLS_R[i];
  for (int i = 0; errors && i < NC_ERR; i++) names[nc++] = COLS_ERR[i];
  for (int i = 0; errors && with_r && i < NC_R_ERR; i++) names[nc++] = COLS_R_ERR[i];
  if (!(t = ewdls_cli_table_alloc(nc, names))) {
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory");
    goto fail;
  }
  const double rate = d0 / (d * d); /* 1 D0/d^2 in 1/s (eq. 4) */
  if (!(isfinite(d0) && d0 > 0 && isfinite(rate))) {
    s = ewdls_status_set(EWDLS_EINVAL,
                         "--viscosity: D0 = k_B T/(6 pi eta a) = %g m^2/s (1 D0/d^2 = %g 1/s) is not a finite positive "
                         "rate (check --temperature, --viscosity, --radius)", d0, rate);
    goto fail;
  }
  for (size_t i = 0; i < nth; i++)
    for (size_t j = 0; j < nar; j++) {
      double qpar, qperp, qpar_r = 0.0, pp = 0.0, pr = 0.0;
      if ((s = scattering_vector(lambda * NM, n2, theta[i] * DEG, alpha_r[j] * DEG, d, &qpar, &qperp))) goto fail;
      if ((s = query_gamma_check(gt, 2, QPAR_LIMIT, &qpar, 1)) || (s = query_gamma_check(gt, 1, QPERP_LIMIT, &qperp, 1)))
        goto fail;
      if (with_r) {
        /* the back-reflected wave runs the other way: theta_R = 180 deg - theta (eq. 8) */
        double qperp_r;
        if ((s = scattering_vector(lambda * NM, n2, (180.0 - theta[i]) * DEG, alpha_r[j] * DEG, d, &qpar_r, &qperp_r)))
          goto fail;
        if ((s = query_gamma_check(gt, 2, QPAR_R_LIMIT, &qpar_r, 1))) goto fail;
        if ((s = ewdls_experiment_form_factor(kd, qpar, qperp, &pp)) ||
            (s = ewdls_experiment_form_factor(kd, qpar_r, qperp, &pr)))
          goto fail;
      }
      for (size_t k = 0; k < nphi; k++) {
        ewdls_gamma_parts g, gr;
        if ((s = ewdls_gamma_eval(gt, kd, qpar, qperp, phi[k], &g))) goto fail;
        double row[NC_MAX] = {theta[i], alpha_r[j], phi[k], kd, qpar, qperp, d0, g.gamma1.val, g.gamma2.val,
                              g.gamma.val, g.gamma1.val * rate, g.gamma2.val * rate, g.gamma.val * rate};
        size_t c = NC;
        double bc = 0.0, bc_err = 0.0;
        if (with_r) {
          if ((s = ewdls_gamma_eval(gt, kd, qpar_r, qperp, phi[k], &gr))) goto fail;
          if ((s = ewdls_experiment_backreflection(pp, g.gamma.val, refl, pr, gr.gamma.val, &bc))) goto fail;
          const double wp = pp / (pp + refl * pr); /* > 0: checked by the call above */
          bc_err = wp * g.gamma.err + (1.0 - wp) * gr.gamma.err;
          const double more[NC_R] = {qpar_r, pp, pr, gr.gamma.val, bc, bc * rate};
          for (int m = 0; m < NC_R; m++) row[c++] = more[m];
        }
        if (errors) {
          const double e[NC_ERR] = {g.gamma1.err, g.gamma2.err, g.gamma.err, g.gamma.err * rate};
          for (int m = 0; m < NC_ERR; m++) row[c++] = e[m];
          if (with_r) row[c++] = bc_err, row[c++] = bc_err * rate;
        }
        if ((s = ewdls_cli_table_add_row(t, row))) goto fail;
      }
    }
  query_phi_warn(PROG, phi_max);
  if ((s = ewdls_cli_table_print(t, stdout, fmt))) goto fail;
  goto done;
fail:
  rc = ewdls_cli_fail(PROG, s);
done:
  ewdls_cli_table_free(t);
  ewdls_gamma_table_free(gt);
  ewdls_db_close(db);
  free(theta);
  free(alpha_r);
  free(phi);
  return rc;
}
