/* stage_self.c: evaluate the pair mobility on the self-part quadrature nodes. */
#include "stage_self.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "steps.h"

/* Presets: orders from the convergence table in docs/hydrodynamics.md; node counts
 * from the rule-convergence study in docs/derivations/self-part.md. */
static const stage_self_preset PRESETS[] = {
    /* "smoke": for the generator's own tests (resume, determinism): seconds, errors ~1e-2 */
    {"smoke", 4, {4, 4, 4}, {3, 3, 3}, 4, 2, 2, 2, 10},
    {"draft", 6, {8, 8, 8}, {5, 5, 5}, 10, 3, 7, 4, 24},
    {"standard", 8, {12, 12, 12}, {8, 8, 8}, 14, 6, 13, 7, 40},
    /* "high": the reference of the error-vs-time study (docs/accuracy.md): order and
     * rules one step beyond standard, about 6x its cost */
    {"high", 10, {14, 14, 14}, {10, 10, 10}, 16, 7, 17, 9, 49},
};
/* Gap grid (units of a): log-spaced near contact (1e-4 resolves the contact region for
 * kd <= 50; the weight of smaller gaps is < 2.5e-3 and Delta/f is smooth there),
 * uniform where Delta changes fastest (gaps 0.5 .. 10: a log grid left leave-one-out
 * interpolation errors of 2e-2 there), with a node at gap 2 (z1 = 3), where sphere 2
 * first fits between sphere 1 and the wall and Delta's curvature jumps; log-spaced
 * again to 200, beyond which the analytic far tail of ewdls_g2.h takes over. */
#define GAP_MIN 1e-4
#define GAP_NEAR 0.5
#define GAP_KINK 2.0
#define GAP_MID 10.0
#define GAP_MAX 200.0

const stage_self_preset *stage_self_preset_find(const char *name) {
  for (size_t i = 0; i < sizeof PRESETS / sizeof *PRESETS; i++)
    if (name && strcmp(PRESETS[i].name, name) == 0) return &PRESETS[i];
  return NULL;
}

double *stage_self_gaps(const stage_self_preset *p) {
  double *g = malloc(p->ngap * sizeof *g);
  if (!g) return NULL;
  size_t k = 0;
  for (size_t i = 0; i < p->nnear; i++) g[k++] = GAP_MIN * pow(GAP_NEAR / GAP_MIN, (double)i / (double)(p->nnear - 1));
  for (size_t i = 1; i <= p->nmid1; i++) g[k++] = GAP_NEAR + (GAP_KINK - GAP_NEAR) * (double)i / (double)p->nmid1;
  for (size_t i = 1; i <= p->nmid2; i++) g[k++] = GAP_KINK + (GAP_MID - GAP_KINK) * (double)i / (double)p->nmid2;
  for (size_t i = 1; i <= p->nfar; i++) g[k++] = GAP_MID * pow(GAP_MAX / GAP_MID, (double)i / (double)p->nfar);
  return g;
}

/* The four results of one height: the fine rule at the preset's order L (the value); the
 * coarse rule at L (quadrature error |fine - coarse|); embedded in the same solves, at L - 2;
 * and the coarse rule at L' = L + ORDER_CHECK by separate solves.  Delta converges in L only
 * algebraically (the near-contact configurations: sphere 2 touching sphere 1, or both spheres
 * and the wall; the corrected near-contact pair's error falls like L^-2.6 over L = 8 .. 16,
 * docs/hydrodynamics.md "Convergence and cost"), so no single step contains the error of L:
 * at the standard order 8 the step to 6 was 2.3x below |Delta(8) - Delta(16)| at gap 0.036, the
 * step to 12 1.26x below it at gap 0.26 (build/bench/bench_self_floor GAP, docs/accuracy.md
 * §8).  With e(L) ~ A L^-p and p >= P_MIN, |e(L)| <= |Delta(L) - Delta(L')| / (1 - (L/L')^P_MIN);
 * the embedded step is added for the non-monotone cases (at gap 1, Delta(12) lies farther from
 * Delta(16) than Delta(8) does).  Sets of samples: fine at L, coarse at L with L - 2 embedded,
 * coarse at L'. */
#define NRULE 4
#define NSET 2
#define NSAMPLESET 3
#define ORDER_CHECK 4
/* Slowest algebraic rate assumed: the steps of Delta at gap 5.08 (L = 8 -> 10, 12, 16) fit
 * p = 3, at gap 0.036 p ~ 6, the near-contact pair p = 2.6 (same references). */
#define P_MIN 2.0

int stage_self_run(const stage_self_preset *p, const double *gaps, samples_ctx *ctx, double *dpar, double *dperp,
                   double *epar, double *eperp, int *complete) {
  const size_t ng = p->ngap;
  ewdls_self_rule **rules = calloc(ng * NSET, sizeof *rules);
  const ewdls_self_rule_size *size[NSET] = {&p->fine, &p->coarse};
  /* per sample set: its rule (0 fine, 1 coarse), order and embedded lower order */
  const int set_rule[NSAMPLESET] = {0, 1, 1};
  const int set_order[NSAMPLESET] = {p->order, p->order, p->order + ORDER_CHECK};
  const int set_low[NSAMPLESET] = {0, p->order - 2, 0};
  ewdls_cache_key *keys = NULL;
  ewdls_cache_value *val = NULL;
  double *g = NULL;
  int s = EWDLS_SUCCESS;
  if (!rules) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  size_t n = 0, gmax = 0;
  gen_step st;
  gen_step_begin(&st);
  for (size_t i = 0; i < ng && !s; i++) {
    for (int r = 0; r < NSET; r++) {
      if ((s = ewdls_self_rule_alloc(1.0 + gaps[i], size[r], &rules[i * NSET + r]))) break;
      const ewdls_self_rule *rl = rules[i * NSET + r];
      if (rl->n > gmax) gmax = rl->n;
    }
    for (int k = 0; k < NSAMPLESET && !s; k++) n += rules[i * NSET + set_rule[k]]->n;
  }
  if (!s) {
    keys = calloc(n ? n : 1, sizeof *keys);
    val = malloc(n * sizeof *val);
    g = malloc(2 * gmax * sizeof *g);
    if (!keys || !val || !g) s = ewdls_status_set(EWDLS_ENOMEM, "out of memory (%zu samples)", n);
  }
  size_t m = 0;
  for (size_t i = 0; i < ng && !s; i++)
    for (int k = 0; k < NSAMPLESET; k++) {
      const ewdls_self_rule *rl = rules[i * NSET + set_rule[k]];
      for (size_t j = 0; j < rl->n; j++, m++) keys[m] = samples_key(rl->z1, rl->z2[j], rl->rho[j], set_order[k], set_low[k]);
    }
  if (!s) gen_step_end(&st, NULL, "self part: rules");
  if (!s) s = samples_run(ctx, "self part", n, keys, val, complete);
  gen_step_begin(&st);
  m = 0;
  for (size_t i = 0; i < ng && !s && *complete; i++) {
    double a[NRULE][2];
    const ewdls_self_rule *fine = rules[i * NSET], *coarse = rules[i * NSET + 1];
    /* result r: 0 fine at L, 1 coarse at L, 2 coarse at L - 2 (embedded in the samples of 1),
     * 3 coarse at L + 4; offsets of their samples from m */
    const size_t off[NRULE] = {0, fine->n, fine->n, fine->n + coarse->n};
    for (int r = 0; r < NRULE; r++) {
      const ewdls_self_rule *rl = r ? coarse : fine;
      const ewdls_cache_value *v = val + m + off[r];
      /* Azimuthal average of the lab-frame xx component: (xx + yy)/2 of the frame
       * with sphere 2 on the x axis (docs/derivations/self-part.md).  The integrand
       * mu11 - f(gap) is the solver's dmu11, computed directly (docs/derivations/pair.md
       * §10): formed by subtraction it would keep ~1e-16 absolute, which the far shell's
       * weights (up to 3.3e9 at gap 200) multiply. */
      for (size_t j = 0; j < rl->n; j++) {
        const double(*dmu)[3] = r == 2 ? v[j].dmu11_low : v[j].dmu11;
        g[j] = 0.5 * (dmu[0][0] + dmu[1][1]);
        g[rl->n + j] = dmu[2][2];
      }
      ewdls_self_reduce(rl, g, g + rl->n, &a[r][0], &a[r][1]);
    }
    m += fine->n + 2 * coarse->n;
    dpar[i] = a[0][0];
    dperp[i] = a[0][1];
    /* Quadrature error ~ fine - coarse (an overestimate for a converging rule), plus the
     * multipole truncation error bounded from the steps to L - 2 and to L' (above). */
    const double tail = 1.0 / (1.0 - pow((double)p->order / (double)(p->order + ORDER_CHECK), P_MIN));
    epar[i] = fabs(a[0][0] - a[1][0]) + fabs(a[1][0] - a[2][0]) + tail * fabs(a[1][0] - a[3][0]);
    eperp[i] = fabs(a[0][1] - a[1][1]) + fabs(a[1][1] - a[2][1]) + tail * fabs(a[1][1] - a[3][1]);
  }
  if (!s && *complete) gen_step_end(&st, NULL, "self part: Delta sums");
  for (size_t i = 0; i < ng * NSET; i++) ewdls_self_rule_free(rules[i]);
  free(rules);
  free(keys);
  free(val);
  free(g);
  if (s == EWDLS_ENOMEM && !*ewdls_status_message()) ewdls_status_set(s, "out of memory (self-part rules)");
  return s;
}
