/* pair_transform.c: surface grid and the vector-spherical-harmonic projection.
 *
 * Grid: nth Gauss-Legendre nodes in x = cos(theta), nph = 2 nth uniform nodes in phi.
 * A real field f on the unit sphere is projected on the real orthonormal harmonics
 *   f_nm^c = int f h_nm^c dOmega = c_m sum_i w_i Pbar_nm(x_i) (2 pi/nph) Re F_i(m),
 *   f_nm^s = -c_m sum_i w_i Pbar_nm(x_i) (2 pi/nph) Im F_i(m),
 * F_i(m) = sum_k f(theta_i, phi_k) e^{-i m phi_k} (FFTW r2c, one transform per ring).
 * Exact for band-limited f of degree <= 2 nth - 1 - n in theta and < nph - m in phi.
 * The Lamb surface coefficients of a velocity V (r-independent extension) follow from
 * the radial and tangential parts (docs/derivations/pair.md):
 *   X = (V_r)_nm,  Y = -2 X + int V_t . grad_s h,  Z = -int V_t . (r^ x grad_s h),
 * with grad_s h = theta^ d_theta h + phi^ (1/sin th) d_phi h and
 * r^ x grad_s h = phi^ d_theta h - theta^ (1/sin th) d_phi h.
 */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_legendre.h>

#include "pair_internal.h"
#include "gsl_internal.h"

/* Two Newton steps on P_n(x) = 0 from GSL's node, weight 2/((1 - x^2) P_n'(x)^2):
 * GSL's computed (non-tabulated) rules were measured at ~1e-12 for some n. */
static void gl_refine(int n, double *x, double *w) {
  double dp = 1.0;
  for (int it = 0; it < 3; it++) {
    double p0 = 1.0, p1 = *x;
    for (int k = 2; k <= n; k++) {
      const double p2 = ((2.0 * k - 1.0) * *x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    if (n == 1) p0 = 1.0;
    dp = n * (*x * p1 - p0) / (*x * *x - 1.0);
    if (it < 2) *x -= p1 / dp;
  }
  *w = 2.0 / ((1.0 - *x * *x) * dp * dp);
}

void pair_grid_free(ewdls_pair_workspace *ws) {
  free(ws->xth);
  free(ws->wth);
  free(ws->sth);
  free(ws->cph);
  free(ws->sph);
  free(ws->trig);
  free(ws->er);
  free(ws->et);
  free(ws->ep);
  free(ws->Pb);
  free(ws->dPb);
  free(ws->mPs);
  free(ws->snm);
  if (ws->plan) fftw_destroy_plan(ws->plan);
  if (ws->plan_half) fftw_destroy_plan(ws->plan_half);
  ws->plan = ws->plan_half = NULL;
  if (ws->fin) fftw_free(ws->fin);
  if (ws->fout) fftw_free(ws->fout);
  ws->fin = NULL;
  ws->fout = NULL;
}

int pair_grid_init(ewdls_pair_workspace *ws, int nth) {
  const int L = ws->L;
  ws->nth = nth;
  ws->nph = 2 * nth;
  ws->nnode = ws->nth * ws->nph;
  const int nth_ = ws->nth, nph = ws->nph, nn = ws->nnode;
  const int nlm = (L + 1) * (L + 2) / 2;
  ws->xth = malloc(nth_ * sizeof(double));
  ws->wth = malloc(nth_ * sizeof(double));
  ws->sth = malloc(nth_ * sizeof(double));
  ws->cph = malloc(nph * sizeof(double));
  ws->sph = malloc(nph * sizeof(double));
  ws->trig = malloc((size_t)2 * (L + 1) * nph * sizeof(double));
  ws->er = malloc(3 * nn * sizeof(double));
  ws->et = malloc(3 * nn * sizeof(double));
  ws->ep = malloc(3 * nn * sizeof(double));
  ws->Pb = malloc((size_t)nlm * nth_ * sizeof(double));
  ws->dPb = malloc((size_t)nlm * nth_ * sizeof(double));
  ws->mPs = malloc((size_t)nlm * nth_ * sizeof(double));
  ws->snm = malloc((size_t)(ws->nmax + 1) * (ws->nmax + 2) / 2 * sizeof(double));
  const size_t nfin = (size_t)ws->batch * 3 * nth_ * nph;
  const size_t nfout = (size_t)ws->batch * 3 * nth_ * (nph / 2 + 1);
  ws->fin = fftw_malloc(nfin * sizeof(double));
  ws->fout = fftw_malloc(nfout * sizeof(fftw_complex));
  gsl_integration_glfixed_table *gl = EWDLS_GSL_ALLOC(gsl_integration_glfixed_table_alloc((size_t)nth_));
  double *leg = malloc(gsl_sf_legendre_array_n((size_t)L) * sizeof(double));
  double *dleg = malloc(gsl_sf_legendre_array_n((size_t)L) * sizeof(double));
  if (!ws->xth || !ws->wth || !ws->sth || !ws->cph || !ws->sph || !ws->trig || !ws->er || !ws->et || !ws->ep ||
      !ws->Pb || !ws->dPb || !ws->mPs || !ws->snm || !ws->fin || !ws->fout || !gl || !leg || !dleg) {
    if (gl) gsl_integration_glfixed_table_free(gl);
    free(leg);
    free(dleg);
    return ewdls_status_set(EWDLS_ENOMEM, "pair workspace: out of memory (L = %d, %d x %d grid)", L,
                            nth_, nph);
  }
  memset(ws->fin, 0, nfin * sizeof(double));
  for (int i = 0; i < nth_; i++) {
    double x, w;
    gsl_integration_glfixed_point(-1.0, 1.0, (size_t)i, &x, &w, gl);
    gl_refine(nth_, &x, &w);
    ws->xth[i] = x;
    ws->wth[i] = w;
    ws->sth[i] = sqrt((1.0 - x) * (1.0 + x));
    int s = EWDLS_GSL(gsl_sf_legendre_deriv_alt_array_e(GSL_SF_LEGENDRE_SPHARM, (size_t)L, x, -1.0, leg, dleg));
    if (s) {
      gsl_integration_glfixed_table_free(gl);
      free(leg);
      free(dleg);
      return ewdls_status_set(EWDLS_EFAILED, "pair workspace: Legendre functions failed at x = %g", x);
    }
    for (int n = 0; n <= L; n++)
      for (int m = 0; m <= n; m++) {
        const size_t j = gsl_sf_legendre_array_index((size_t)n, (size_t)m);
        const size_t o = (size_t)(n * (n + 1) / 2 + m) * nth_ + i;
        ws->Pb[o] = leg[j];
        ws->dPb[o] = dleg[j];
        ws->mPs[o] = m * leg[j] / ws->sth[i];
      }
  }
  gsl_integration_glfixed_table_free(gl);
  free(leg);
  free(dleg);
  for (int k = 0; k < nph; k++) {
    const double ph = 2.0 * M_PI * k / nph;
    ws->cph[k] = cos(ph);
    ws->sph[k] = sin(ph);
    for (int m = 0; m <= L; m++) {
      /* m k reduced mod nph: the angle stays in [0, 2 pi) for an accurate cos, sin */
      const double a = 2.0 * M_PI * (double)((m * k) % nph) / nph;
      ws->trig[2 * ((size_t)m * nph + k)] = cos(a);
      ws->trig[2 * ((size_t)m * nph + k) + 1] = sin(a);
    }
  }
  for (int i = 0; i < nth_; i++)
    for (int k = 0; k < nph; k++) {
      const int o = 3 * (i * nph + k);
      const double ct = ws->xth[i], st = ws->sth[i], cp = ws->cph[k], sp = ws->sph[k];
      ws->er[o] = st * cp, ws->er[o + 1] = st * sp, ws->er[o + 2] = ct;
      ws->et[o] = ct * cp, ws->et[o + 1] = ct * sp, ws->et[o + 2] = -st;
      ws->ep[o] = -sp, ws->ep[o + 1] = cp, ws->ep[o + 2] = 0.0;
    }
  for (int n = 0; n <= ws->nmax; n++)
    for (int m = 0; m <= n; m++) ws->snm[n * (n + 1) / 2 + m] = pair_real_scale(n, m);
  /* FFTW planning: not thread-safe (documented in ewdls_pair.h). */
  int len = nph;
  ws->plan = fftw_plan_many_dft_r2c(1, &len, ws->batch * 3 * nth_, ws->fin, NULL, 1, nph, ws->fout,
                                    NULL, 1, nph / 2 + 1, FFTW_ESTIMATE);
  /* the m = 0 wall images have 3 columns, half the batch: their rings only, instead of
   * transforming the unused half (bitwise the same coefficients: the friction at L = 4, 8, 12
   * is unchanged to the last bit, %a) */
  ws->plan_half = fftw_plan_many_dft_r2c(1, &len, ws->batch / 2 * 3 * nth_, ws->fin, NULL, 1, nph, ws->fout,
                                         NULL, 1, nph / 2 + 1, FFTW_ESTIMATE);
  if (!ws->plan || !ws->plan_half) return ewdls_status_set(EWDLS_EFAILED, "pair workspace: FFTW planning failed");
  return EWDLS_SUCCESS;
}

void pair_project(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec) {
  const int L = ws->L, nth = ws->nth, nph = ws->nph, nf = nph / 2 + 1;
  if (mmax > L) mmax = L;
  fftw_execute(2 * ncol <= ws->batch ? ws->plan_half : ws->plan);
  const double sc = 2.0 * M_PI / nph;
  /* nth <= 4 L + 16 <= 176 (pair_workspace_alloc_grid) */
  double buf[6 * 192];
  for (int c = 0; c < ncol; c++) {
    double *coef = out[c];
    const fftw_complex *F = ws->fout + (size_t)c * 3 * nth * nf;
    for (int m = 0; m <= mmax; m++) {
      double *rc = buf, *rs = buf + nth, *tc = buf + 2 * nth, *ts = buf + 3 * nth, *pc = buf + 4 * nth,
             *ps = buf + 5 * nth;
      for (int i = 0; i < nth; i++) {
        const double complex fr = F[(0 * nth + i) * nf + m], ft = F[(1 * nth + i) * nf + m],
                             fp = F[(2 * nth + i) * nf + m];
        const double w = ws->wth[i] * sc;
        rc[i] = w * creal(fr), rs[i] = -w * cimag(fr);
        tc[i] = w * creal(ft), ts[i] = -w * cimag(ft);
        pc[i] = w * creal(fp), ps[i] = -w * cimag(fp);
      }
      const double cm = m > 0 ? M_SQRT2 : 1.0;
      for (int n = m > 1 ? m : 1; n <= L; n++) {
        const double *P = ws->Pb + (size_t)(n * (n + 1) / 2 + m) * nth;
        const double *dP = ws->dPb + (size_t)(n * (n + 1) / 2 + m) * nth;
        const double *Q = ws->mPs + (size_t)(n * (n + 1) / 2 + m) * nth;
        double xc = 0, xs = 0, gc = 0, hc = 0, gs = 0, hs = 0;
        const int sc_ = sec ? sec[c] : -1;
        if (sc_ != 1)
          for (int i = 0; i < nth; i++) {
            xc += P[i] * rc[i];
            gc += dP[i] * tc[i] - Q[i] * ps[i];
            hs += dP[i] * ps[i] - Q[i] * tc[i];
          }
        if (sc_ != 0)
          for (int i = 0; i < nth; i++) {
            xs += P[i] * rs[i];
            hc += dP[i] * pc[i] + Q[i] * ts[i];
            gs += dP[i] * ts[i] + Q[i] * pc[i];
          }
        xc *= cm, xs *= cm, gc *= cm, hc *= cm, gs *= cm, hs *= cm;
        coef[pair_cidx(L, PAIR_X, 0, n, m)] = xc;
        coef[pair_cidx(L, PAIR_X, 1, n, m)] = xs;
        coef[pair_cidx(L, PAIR_Y, 0, n, m)] = -2.0 * xc + gc;
        coef[pair_cidx(L, PAIR_Y, 1, n, m)] = -2.0 * xs + gs;
        coef[pair_cidx(L, PAIR_Z, 0, n, m)] = -hc;
        coef[pair_cidx(L, PAIR_Z, 1, n, m)] = -hs;
      }
    }
  }
}
