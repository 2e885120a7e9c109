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
 * Fields of known mirror parity (the wall images of pair_solve.c, given at the half nodes
 * phi_k <= pi) take pair_project_half: F_i(m) for m <= mmax as a cosine (even) or sine (odd)
 * sum over the half ring instead of the FFT of the mirrored full ring (docs/derivations/pair.md
 * §9); the same F_i(m) to rounding (the friction moves by <= 4.4e-16 mu0 at L = 8 and 12, six
 * configurations, build/bench/bench_pair_profile L dump).  Cost at L = 8 (perf record -D 1500
 * build/bench/bench_pair_profile 8 1500): ring transforms and Legendre sums of the cross images
 * 32 % of a call with the FFT (FFTW 23 %), 21 % of a call a quarter shorter with these sums.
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

/* Row width of the ring-sum table ws->dft: the orders 0..L padded to a multiple of 4 (the
 * padding is zero), for the fixed-width sums of pair_project_half. */
static int dft_width(int L) { return (L + 4) / 4 * 4; }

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
  free(ws->dft);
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
  ws->dft = calloc((size_t)2 * (nph / 2 + 1) * dft_width(L), sizeof(double));
  const size_t nfin = (size_t)ws->batch * 3 * nth_ * nph;
  const size_t nfout = (size_t)ws->batch * 3 * nth_ * (nph / 2 + 1);
  ws->fin = fftw_malloc(nfin * sizeof(double));
  ws->fout = fftw_malloc(nfout * sizeof(fftw_complex));
  gsl_integration_glfixed_table *gl = EWDLS_GSL_ALLOC(gsl_integration_glfixed_table_alloc((size_t)nth_));
  double *leg = malloc(gsl_sf_legendre_array_n((size_t)L) * sizeof(double));
  double *dleg = malloc(gsl_sf_legendre_array_n((size_t)L) * sizeof(double));
  if (!ws->xth || !ws->wth || !ws->sth || !ws->cph || !ws->sph || !ws->trig || !ws->er || !ws->et || !ws->ep ||
      !ws->Pb || !ws->dPb || !ws->mPs || !ws->snm || !ws->dft || !ws->fin || !ws->fout || !gl || !leg || !dleg) {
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
  /* the ring transform of a field even in phi, F(m) = f_0 + (-1)^m f_{nph/2} + 2 sum_{0<k<nph/2}
   * f_k cos(m phi_k), and of an odd one, Im F(m) = -2 sum_{0<k<nph/2} f_k sin(m phi_k)
   * (F of pair_project; its other part vanishes by the parity) */
  for (int k = 0; k <= nph / 2; k++)
    for (int m = 0; m <= L; m++) {
      const double wk = k == 0 || k == nph / 2 ? 1.0 : 2.0;
      const size_t ld = (size_t)dft_width(L);
      ws->dft[(size_t)k * ld + m] = wk * ws->trig[2 * ((size_t)m * nph + k)];
      ws->dft[(size_t)(nph / 2 + 1 + k) * ld + m] = -2.0 * ws->trig[2 * ((size_t)m * nph + k) + 1];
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

/* The Legendre sums of the projection from the ring transforms in ws->fout. */
static void project_spectra(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec) {
  const int L = ws->L, nth = ws->nth, nph = ws->nph, nf = nph / 2 + 1;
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

void pair_project(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec) {
  if (mmax > ws->L) mmax = ws->L;
  fftw_execute(2 * ncol <= ws->batch ? ws->plan_half : ws->plan);
  project_spectra(ws, ncol, mmax, out, sec);
}

void pair_project_half(ewdls_pair_workspace *ws, int ncol, int mmax, double *const *out, const int *sec) {
  const int L = ws->L, nth = ws->nth, h = ws->nph / 2;
  const size_t ld = (size_t)dft_width(L), hr = (size_t)(h + 1) * nth;
  if (mmax > L) mmax = L;
  /* the ring sums S(m) for the orders m <= mmax the Legendre sums read, into the FFT output
   * storage (unused here; it holds 3 nth (h+1) complex per column, more than the 3 nth (L+1)
   * of S and the 2 nth (h/2+1) of the folded rings U, V after the batch's S) */
  double *S = (double *)ws->fout, *U = S + (size_t)ws->batch * 3 * (L + 1) * nth;
  const int km = h / 2;
  double *V = U + (size_t)(km + 1) * nth;
  for (int c = 0; c < ncol; c++)
    for (int comp = 0; comp < 3; comp++) {
      const int odd = (sec[c] == 1) == (comp != 2);
      const double *tab = ws->dft + (size_t)(odd ? h + 1 : 0) * ld;
      const double *G = ws->fin + (size_t)(c * 3 + comp) * hr;
      /* fold phi_k with phi_{h-k} = pi - phi_k: cos(m phi_{h-k}) = (-1)^m cos(m phi_k),
       * sin(m phi_{h-k}) = (-1)^(m+1) sin(m phi_k), so the sums over k <= h/2 take U = f_k +
       * f_{h-k} (cos, m even; sin, m odd) or V = f_k - f_{h-k}; the middle node k = h/2 (h
       * even) enters U alone, the ring ends k = 0, h the cosine sums only (weight 1, dft) */
      for (int k = 0; k <= km; k++) {
        const double *a = G + (size_t)k * nth, *b = G + (size_t)(h - k) * nth;
        double *u = U + (size_t)k * nth, *v = V + (size_t)k * nth;
        if (2 * k == h)
          for (int i = 0; i < nth; i++) u[i] = a[i], v[i] = 0.0;
        else
          for (int i = 0; i < nth; i++) u[i] = a[i] + b[i], v[i] = a[i] - b[i];
      }
      for (int m = 0; m <= mmax; m++) {
        double *Sm = S + ((size_t)(c * 3 + comp) * (L + 1) + m) * nth;
        const double *src = ((m + odd) & 1) ? V : U;
        int i0 = 0;
        /* four rings at a time: the sums stay in registers */
        for (; i0 + 4 <= nth; i0 += 4) {
          double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
          for (int k = odd; k <= km; k++) {
            const double t = tab[(size_t)k * ld + m], *g = src + (size_t)k * nth + i0;
            a0 += t * g[0], a1 += t * g[1], a2 += t * g[2], a3 += t * g[3];
          }
          Sm[i0] = a0, Sm[i0 + 1] = a1, Sm[i0 + 2] = a2, Sm[i0 + 3] = a3;
        }
        for (; i0 < nth; i0++) {
          double a0 = 0;
          for (int k = odd; k <= km; k++) a0 += tab[(size_t)k * ld + m] * src[(size_t)k * nth + i0];
          Sm[i0] = a0;
        }
      }
    }
  /* the Legendre sums of project_spectra for the sector's parts (the others vanish):
   * sector 0: Re F_r, Re F_theta, Im F_phi; sector 1: Im F_r, Im F_theta, Re F_phi */
  const double sc = 2.0 * M_PI / ws->nph;
  double buf[3 * 192]; /* nth <= 4 L + 16 <= 176 */
  for (int c = 0; c < ncol; c++) {
    double *coef = out[c];
    const int s1 = sec[c] == 1;
    for (int m = 0; m <= mmax; m++) {
      double *a = buf, *b = buf + nth, *p = buf + 2 * nth;
      const double *Sr = S + ((size_t)(c * 3 + 0) * (L + 1) + m) * nth, *St = Sr + (size_t)(L + 1) * nth,
                   *Sp = St + (size_t)(L + 1) * nth;
      for (int i = 0; i < nth; i++) {
        const double w = ws->wth[i] * sc;
        if (s1) /* rs, ts, pc of project_spectra */
          a[i] = -w * Sr[i], b[i] = -w * St[i], p[i] = w * Sp[i];
        else /* rc, tc, ps */
          a[i] = w * Sr[i], b[i] = w * St[i], p[i] = -w * Sp[i];
      }
      const double cm = m > 0 ? M_SQRT2 : 1.0;
      for (int n = m > 1 ? m : 1; n <= L; n++) {
        const double *P = ws->Pb + (size_t)(n * (n + 1) / 2 + m) * nth;
        const double *dP = ws->dPb + (size_t)(n * (n + 1) / 2 + m) * nth;
        const double *Q = ws->mPs + (size_t)(n * (n + 1) / 2 + m) * nth;
        double x = 0, g = 0, z = 0;
        if (s1)
          for (int i = 0; i < nth; i++) {
            x += P[i] * a[i];
            z += dP[i] * p[i] + Q[i] * b[i];
            g += dP[i] * b[i] + Q[i] * p[i];
          }
        else
          for (int i = 0; i < nth; i++) {
            x += P[i] * a[i];
            g += dP[i] * b[i] - Q[i] * p[i];
            z += dP[i] * p[i] - Q[i] * b[i];
          }
        x *= cm, g *= cm, z *= cm;
        coef[pair_cidx(L, PAIR_X, s1, n, m)] = x;
        coef[pair_cidx(L, PAIR_Y, s1, n, m)] = -2.0 * x + g;
        coef[pair_cidx(L, PAIR_Z, 1 - s1, n, m)] = -z;
        coef[pair_cidx(L, PAIR_X, 1 - s1, n, m)] = 0.0;
        coef[pair_cidx(L, PAIR_Y, 1 - s1, n, m)] = 0.0;
        coef[pair_cidx(L, PAIR_Z, s1, n, m)] = 0.0;
      }
    }
  }
}
