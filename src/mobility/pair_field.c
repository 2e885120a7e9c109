/* pair_field.c: velocity fields of the Lamb modes of one sphere and their wall images.
 *
 * Lamb's exterior solution (Happel & Brenner 1965, eq. 3-2.4; docs/derivations/pair.md §3), eta = 1,
 * for a single irregular harmonic of degree -(n+1):
 *   pressure mode  p = Theta:   u = alpha_n r^2 grad p + beta_n r p,
 *                               alpha_n = -(n-2)/(2n(2n-1)), beta_n = (n+1)/(n(2n-1)),
 *   potential mode Phi = Theta: u = grad Phi,
 *   rotlet mode    chi = Theta: u = grad chi x r.
 * Wall image (Lorentz 1907 reflection, docs/derivations/pair.md §5): for the field point x, height
 * h = x_z > 0, xbar = (x, y, -z), S = diag(1, 1, -1),
 *   u*(x) = -u(xbar) + 2h S (grad u_z)(xbar) + h^2 S (grad p)(xbar).
 * grad u_z from the ladders: for the rotlet mode u_z = -d_phi chi = -i m chi; for the
 * potential mode u_z = d_z Phi = -Theta_{n+1}^m; for the pressure mode
 *   grad u_z = alpha_n (-2 r Theta_{n+1}^m - r^2 grad Theta_{n+1}^m)
 *            + beta_n (e_z Theta_n^m + z grad Theta_n^m).
 * Units: velocity per unit harmonic coefficient, lengths in a.
 */
#include "pair_internal.h"


void pair_mode_velocity(const double complex *T, int nmax, const double d[3], int n, int m,
                        double complex u[3][3]) {
  double al, be;
  pair_lamb_alpha_beta(n, &al, &be);
  double complex g[3];
  pair_grad_theta(T, nmax, n, m, g);
  const double complex t = pair_theta(T, nmax, n, m);
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int k = 0; k < 3; k++) {
    u[0][k] = al * r2 * g[k] + be * d[k] * t;
    u[1][k] = g[k];
  }
  u[2][0] = g[1] * d[2] - g[2] * d[1];
  u[2][1] = g[2] * d[0] - g[0] * d[2];
  u[2][2] = g[0] * d[1] - g[1] * d[0];
}

void pair_mode_image(const double complex *T, int nmax, const double dbar[3], double height, int n,
                     int m, double complex u[3][3]) {
  (void)nmax; /* every entry read exists for n + 2 <= nmax (pair_mode_image_at) */
  double al, be;
  pair_lamb_alpha_beta(n, &al, &be);
  const double r2 = dbar[0] * dbar[0] + dbar[1] * dbar[1] + dbar[2] * dbar[2];
  pair_mode_image_at(T, dbar, r2, height, n, m, al, be, u);
}

void pair_lamb_weights(int n, double *pX, double *fX, double *pY, double *fY, double *cZ) {
  /* p_{-n-1} = (2n-1)/(n+1) [(n+2) X + Y],  Phi_{-n-1} = [n X + Y]/(2(n+1)),
   * chi_{-n-1} = Z/(n(n+1))  (docs/derivations/pair.md §3 with a = eta = 1) */
  const double nn = n;
  *pX = (2.0 * nn - 1.0) * (nn + 2.0) / (nn + 1.0);
  *pY = (2.0 * nn - 1.0) / (nn + 1.0);
  *fX = nn / (2.0 * (nn + 1.0));
  *fY = 1.0 / (2.0 * (nn + 1.0));
  *cZ = 1.0 / (nn * (nn + 1.0));
}
