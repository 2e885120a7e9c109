/* pair_axial.c: the sphere-sphere (direct) coupling blocks, evaluated in the frame of the
 * line of centres and rotated into the laboratory frame (docs/derivations/pair.md §9).
 *
 * In the axial frame (source at the origin, target centre at (0, 0, sigma)) the field of the
 * source mode built on Theta_n^m has, in the target's spherical components, the form
 * G(theta) e^{i m phi}: rotating about the axis multiplies Theta_n^m by e^{i m alpha} and the
 * Lamb mode constructions commute with rotations.  So its projection on the target couples
 * to order m only, its phi-transform is exact (no aliasing in phi) and only the nth
 * Gauss-Legendre nodes of one meridian are needed, instead of the nth x 2 nth nodes of the
 * laboratory-frame evaluation (pair_solve.c add_image_block):
 *   F_i(m) = sum_k Re(G_i e^{i m phi_k}) e^{-i m phi_k} = (nph/2) G_i  (m > 0),  nph Re G_i  (m = 0),
 * the ring transforms of pair_transform.c's projection, whose Legendre sums follow unchanged.
 *
 * The wall image of a sphere on itself has the same symmetry about the vertical through
 * the sphere (the wall is invariant under rotations about it): its block is computed the
 * same way, in the laboratory frame, with no rotation.
 *
 * The Lamb coefficients (X, Y, Z) of a surface velocity are scalar functions on the sphere
 * (r.V, the surface divergence and surface curl of its tangential part), so under a proper
 * rotation R (axial -> laboratory, R e_z = e, e the unit vector of the line of centres)
 * each type and degree n transforms with the same orthogonal matrix W^n of the real
 * harmonics:  c_ax = W c_lab,  W^n_{mu nu} = int h_nu(R r) h_mu(r) dOmega,
 * and the laboratory block is  K_lab = W^T K_ax W  (docs/derivations/pair.md §9).  With the
 * two spheres in the xz-plane R is a rotation about y, which keeps the mirror y -> -y:
 * W maps cos harmonics to cos harmonics and sin to sin, so the sectors stay apart.
 * W is computed by the grid's quadrature, exact for the product of two degree-n harmonics
 * (degree 2n <= 2L <= 2 nth - 1 in theta, Fourier order 2n < nph in phi).
 */
#include <string.h>

#include "pair_internal.h"

/* Offset of W^n (both mirror types, (n+1)^2 doubles each) in ws->rot. */
static size_t rot_offset(int n) {
  /* sum_{k < n} 2 (k+1)^2 = n (n+1) (2n+1) / 3 */
  return (size_t)n * (n + 1) * (2 * n + 1) / 3;
}

size_t pair_rotation_size(int L) { return rot_offset(L + 1); }

void pair_rotation_build(ewdls_pair_workspace *ws, double cb, double sb) {
  const int L = ws->L, nth = ws->nth, nph = ws->nph;
  double *W = ws->rot;
  memset(W, 0, pair_rotation_size(L) * sizeof(double));
  double complex T[(EWDLS_PAIR_ORDER_MAX + 1) * (EWDLS_PAIR_ORDER_MAX + 2) / 2];
  double hl[2][EWDLS_PAIR_ORDER_MAX + 1], ha[2][EWDLS_PAIR_ORDER_MAX + 1];
  const double dphi = 2.0 * M_PI / nph;
  for (int i = 0; i < nth; i++)
    for (int k = 0; k < nph; k++) {
      const int q = i * nph + k;
      const double *e = ws->er + 3 * q;
      /* R = [[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]]: the axial node r in the laboratory */
      const double u[3] = {cb * e[0] + sb * e[2], e[1], -sb * e[0] + cb * e[2]};
      pair_solid_table(u, L, T); /* |u| = 1: Theta_n^m(u) = (n-m)! P_n^m e^{i m phi} */
      const double wq = ws->wth[i] * dphi;
      for (int n = 1; n <= L; n++) {
        for (int m = 0; m <= n; m++) {
          const double s = ws->snm[n * (n + 1) / 2 + m];
          const double complex t = T[n * (n + 1) / 2 + m];
          hl[0][m] = s * creal(t);
          hl[1][m] = s * cimag(t);
          const double p = (m ? M_SQRT2 : 1.0) * ws->Pb[(size_t)(n * (n + 1) / 2 + m) * nth + i];
          ha[0][m] = wq * p * ws->trig[2 * ((size_t)m * nph + k)];
          ha[1][m] = wq * p * ws->trig[2 * ((size_t)m * nph + k) + 1];
        }
        double *Wn = W + rot_offset(n);
        const int d = n + 1;
        for (int cs = 0; cs < 2; cs++)
          for (int ma = cs; ma <= n; ma++)
            for (int ml = cs; ml <= n; ml++) Wn[(cs * d + ma) * d + ml] += ha[cs][ma] * hl[cs][ml];
      }
    }
}

double pair_rotation_entry(const ewdls_pair_workspace *ws, int n, int cs, int m_ax, int m_lab) {
  return ws->rot[rot_offset(n) + ((size_t)cs * (n + 1) + m_ax) * (n + 1) + m_lab];
}

/* The field point of meridian node i relative to the source (direct: target centre at
 * (0, 0, sigma)) or to its image (wall image of the sphere at height z on itself:
 * dbar = xbar - R, xbar = (x, y, -x_z), pair_field.c), and its height. */
static void meridian_point(const ewdls_pair_workspace *ws, int i, double sigma, double z, double d[3], double *h) {
  const double st = ws->sth[i], ct = ws->xth[i];
  if (z > 0.0) {
    *h = z + ct;
    d[0] = st, d[1] = 0.0, d[2] = -*h - z;
  } else {
    *h = 0.0;
    d[0] = st, d[1] = 0.0, d[2] = sigma + ct;
  }
}

void pair_axial_block(ewdls_pair_workspace *ws, const pair_index *ix, double sigma, double z, double *const K[2]) {
  const int L = ws->L, nth = ws->nth, nmax = ws->nmax, ntab = ws->ntab, mmax = ix->mmax;
  for (int sec = 0; sec < 2; sec++) memset(K[sec], 0, (size_t)ix->ns[sec] * ix->ns[sec] * sizeof(double));
  /* the solid-harmonic tables at the meridian nodes (theta_i, phi = 0) of the target */
  double complex *tab = ws->tab_d;
  for (int i = 0; i < nth; i++) {
    double d[3], h;
    meridian_point(ws, i, sigma, z, d, &h);
    pair_solid_table(d, nmax, tab + (size_t)i * ntab);
  }
  /* G[(t*3 + comp)*nth + i]: type t = X, Y, Z column field, spherical component comp = r, theta, phi */
  double complex G[9 * 192]; /* nth <= 4 L + 16 <= 176 (pair_workspace_alloc_grid) */
  double buf[6 * 192];
  for (int n = 1; n <= L; n++) {
    double w[5];
    pair_lamb_weights(n, &w[0], &w[1], &w[2], &w[3], &w[4]);
    for (int m = 0; m <= n && m <= mmax; m++) {
      const double s = ws->snm[n * (n + 1) / 2 + m];
      for (int i = 0; i < nth; i++) {
        const double st = ws->sth[i], ct = ws->xth[i];
        double d[3], h;
        meridian_point(ws, i, sigma, z, d, &h);
        double complex U[3][3];
        if (z > 0.0)
          pair_mode_image(tab + (size_t)i * ntab, nmax, d, h, n, m, U);
        else
          pair_mode_velocity(tab + (size_t)i * ntab, nmax, d, n, m, U);
        double complex c[3][3];
        pair_mode_columns((const double complex(*)[3])U, s, w, c);
        for (int t = 0; t < 3; t++) {
          const double complex *v = c[t];
          G[(t * 3 + 0) * nth + i] = st * v[0] + ct * v[2];
          G[(t * 3 + 1) * nth + i] = ct * v[0] - st * v[2];
          G[(t * 3 + 2) * nth + i] = v[1];
        }
      }
      /* the cos column is Re(mode), the sin column Im(mode) = Re(-i mode); m = 0 has no sin column */
      const double fm = m ? M_PI : 2.0 * M_PI, cm = m ? M_SQRT2 : 1.0;
      for (int cs = 0; cs <= (m > 0); cs++)
        for (int t = 0; t < 3; t++) {
          const int sec = pair_sector(t, cs), ns = ix->ns[sec];
          const int col = pair_index_get(ix, sec, t, n, m);
          double *rc = buf, *rs = buf + nth, *tc = buf + 2 * nth, *ts = buf + 3 * nth, *pc = buf + 4 * nth,
                 *ps = buf + 5 * nth;
          for (int i = 0; i < nth; i++) {
            double complex g[3];
            for (int c = 0; c < 3; c++) {
              g[c] = G[(t * 3 + c) * nth + i];
              if (cs) g[c] *= -I;
              if (!m) g[c] = creal(g[c]);
              g[c] *= fm * ws->wth[i];
            }
            rc[i] = creal(g[0]), rs[i] = -cimag(g[0]);
            tc[i] = creal(g[1]), ts[i] = -cimag(g[1]);
            pc[i] = creal(g[2]), ps[i] = -cimag(g[2]);
          }
          for (int n2 = m > 1 ? m : 1; n2 <= L; n2++) {
            const size_t o = (size_t)(n2 * (n2 + 1) / 2 + m) * nth;
            const double *P = ws->Pb + o, *dP = ws->dPb + o, *Q = ws->mPs + o;
            /* the Legendre sums of pair_project: sector 0 rows are X, Y of cos and Z of sin */
            double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
            for (int i = 0; i < nth; i++) {
              x0 += P[i] * rc[i];
              y0 += dP[i] * tc[i] - Q[i] * ps[i];
              z0 += dP[i] * ps[i] - Q[i] * tc[i];
              x1 += P[i] * rs[i];
              z1 += dP[i] * pc[i] + Q[i] * ts[i];
              y1 += dP[i] * ts[i] + Q[i] * pc[i];
            }
            x0 *= cm, y0 *= cm, z0 *= cm, x1 *= cm, y1 *= cm, z1 *= cm;
            /* sector sec's rows: X, Y of harmonic type sec and Z of type 1 - sec */
            const double val[3] = {sec ? x1 : x0, sec ? -2.0 * x1 + y1 : -2.0 * x0 + y0, sec ? -z1 : -z0};
            const double other[3] = {sec ? x0 : x1, sec ? -2.0 * x0 + y0 : -2.0 * x1 + y1, sec ? -z0 : -z1};
            double *Ks = K[sec];
            for (int t2 = 0; t2 < 3; t2++) {
              const int row = pair_index_get(ix, sec, t2, n2, m);
              if (row >= 0) Ks[(size_t)row * ns + col] = val[t2];
              if (ws->check_leak && fabs(other[t2]) > ws->leak) ws->leak = fabs(other[t2]);
            }
          }
        }
    }
  }
}

void pair_axial_add(ewdls_pair_workspace *ws, const pair_index *ix, double *const K[2], int rotate,
                    gsl_matrix *const *Am, int src, int tgt) {
  const int L = ix->L;
  for (int sec = 0; sec < 2; sec++) {
    const size_t ns = (size_t)ix->ns[sec];
    gsl_matrix *A = Am[sec];
    double *base = A->data + tgt * ns * A->tda + src * ns;
    const double *Ks = K[sec];
    if (!rotate) {
      for (size_t r = 0; r < ns; r++)
        for (size_t c = 0; c < ns; c++) base[r * A->tda + c] += Ks[r * ns + c];
      continue;
    }
    /* T = K_ax W: row (t2, n2, m) of K_ax couples to the columns (t, n, m) only, so
     * T[(t2, n2, m)][(t, n, nu)] = K_ax[(t2, n2, m)][(t, n, m)] W^n[m][nu].  In a sector the
     * unknowns (t, n, m = cs..n) are consecutive (index_init), as are the W^n[cs][m][.]. */
    double *T = ws->axial_tmp;
    memset(T, 0, ns * ns * sizeof(double));
    for (int t2 = 0; t2 < 3; t2++)
      for (int n2 = 1; n2 <= L; n2++)
        for (int m = t2 == PAIR_Z ? 1 - sec : sec; m <= n2; m++) {
          const int row = pair_index_get(ix, sec, t2, n2, m);
          if (row < 0) continue;
          const double *Kr = Ks + (size_t)row * ns;
          double *Tr = T + (size_t)row * ns;
          for (int t = 0; t < 3; t++) {
            const int cs = t == PAIR_Z ? 1 - sec : sec;
            for (int n = m > 1 ? m : 1; n <= L; n++) {
              const int cax = pair_index_get(ix, sec, t, n, m);
              if (cax < 0) continue;
              const double k = Kr[cax];
              const double *w = ws->rot + rot_offset(n) + ((size_t)cs * (n + 1) + m) * (n + 1);
              double *o = Tr + (cax - (m - cs)); /* column (t, n, nu = cs) */
              for (int nu = cs; nu <= n; nu++) o[nu - cs] = k * w[nu];
            }
          }
        }
    /* K_lab[(t2, n2, mu)][c] = sum_m W^{n2}[m][mu] T[(t2, n2, m)][c] */
    for (int t2 = 0; t2 < 3; t2++) {
      const int cs2 = t2 == PAIR_Z ? 1 - sec : sec;
      for (int n2 = 1; n2 <= L; n2++) {
        const int r0 = pair_index_get(ix, sec, t2, n2, cs2); /* rows (t2, n2, cs2..n2) */
        const double *w = ws->rot + rot_offset(n2) + (size_t)cs2 * (n2 + 1) * (n2 + 1);
        for (int mu = cs2; mu <= n2; mu++) {
          double *out = base + (size_t)(r0 + mu - cs2) * A->tda;
          for (int m = cs2; m <= n2; m++) {
            const double wv = w[m * (n2 + 1) + mu];
            const double *Tr = T + (size_t)(r0 + m - cs2) * ns;
            for (size_t c = 0; c < ns; c++) out[c] += wv * Tr[c];
          }
        }
      }
    }
  }
}
