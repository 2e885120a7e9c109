/* stage_dist.c: H2_dist samples and integrals (stage_dist.h). */
#include "stage_dist.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ewdls_dist.h"
#include "ewdls_structure.h"
#include "progress.h"
#include "steps.h"

static const stage_dist_preset PRESETS[] = {
    {"smoke", 0, 4},
    {"draft", 0, 6},
    {"standard", 1, 6},
    {"high", 2, 10},
};

const stage_dist_preset *stage_dist_preset_find(const char *name) {
  for (size_t i = 0; i < sizeof PRESETS / sizeof *PRESETS; i++)
    if (name && strcmp(PRESETS[i].name, name) == 0) return &PRESETS[i];
  return NULL;
}

static int s2_grid(size_t nk, const double *kd, size_t nqp, const double *qperp, size_t nqa, const double *qpar,
                   double *val, double *err) {
  ewdls_structure_workspace *ws;
  if (ewdls_structure_workspace_alloc(EWDLS_STRUCTURE_WS_DEFAULT, &ws)) return EWDLS_ENOMEM;
  int s = EWDLS_SUCCESS;
  progress pr;
  progress_start(&pr, "s2_dist", nk * nqp * nqa);
  for (size_t i = 0; i < nk && !s; i++) {
    for (size_t j = 0; j < nqp && !s; j++)
      for (size_t k = 0; k < nqa && !s; k++) {
        ewdls_result r;
        s = ewdls_structure_s2_dist(kd[i], qpar[k], qperp[j], ws, &r);
        val[(i * nqp + j) * nqa + k] = r.val;
        err[(i * nqp + j) * nqa + k] = r.err;
      }
    progress_update(&pr, (i + 1) * nqp * nqa, NULL);
  }
  progress_finish(&pr);
  ewdls_structure_workspace_free(ws);
  return s;
}

/* Tasks 0 .. ntasks-1 of a stage on nthreads threads, each writing only its own part of
 * the result (so the result does not depend on who runs which); the first failure's
 * status and message. */
typedef int (*dist_task)(size_t t, size_t ntasks, void *arg);

static int run_tasks(size_t ntasks, int nthreads, dist_task task, void *arg) {
  int status = EWDLS_SUCCESS;
  char msg[512] = "";
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
  for (long t = 0; t < (long)ntasks; t++) {
    const int s = task((size_t)t, ntasks, arg);
    if (s) {
#pragma omp critical(ewdls_dist_task_status)
      if (!status) {
        status = s;
        snprintf(msg, sizeof msg, "%s", ewdls_status_message());
      }
    }
  }
  return status ? ewdls_status_set(status, "%s", msg) : EWDLS_SUCCESS;
}

/* Four parts per thread balance the Q_par values' unequal cost (the lateral kernel's
 * oscillations, so the plan's weights and the sums, grow with Q_par). */
#define PARTS_PER_THREAD 4

/* The plan's weights, part t of ntasks (ewdls_dist_plan_weights_part: bitwise the serial
 * plan, whatever the split): 75 s of CPU for the whole grid at the smoke preset, serial
 * before. */
static int weights_task(size_t t, size_t ntasks, void *plan) { return ewdls_dist_plan_weights_part(plan, t, ntasks); }

/* The integrals at both orders (mu[0..n) at L, mu[n..2n) at the lower order into hv[0..np)
 * and hv[np..2np)): task t is set t % 2 and part t / 2 of the Q_par values
 * (ewdls_dist_execute_part: bitwise the serial execute, whatever the split). */
typedef struct {
  const ewdls_dist_plan *plan;
  size_t n, np;
  const double (*mu)[3][3];
  ewdls_dist_value *hv;
} execute_args;

static int execute_task(size_t t, size_t ntasks, void *arg) {
  const execute_args *a = arg;
  const size_t set = t % 2, part = t / 2;
  return ewdls_dist_execute_part(a->plan, a->mu + set * a->n, part, ntasks / 2, a->hv + set * a->np);
}

int stage_dist_run(const stage_dist_preset *p, size_t nk, const double *kd, size_t nqp, const double *qperp,
                   size_t nqa, const double *qpar, samples_ctx *ctx, double *out[5], double *err[5],
                   int *complete) {
  const size_t np = nk * nqp * nqa;
  ewdls_dist_accuracy acc;
  int s = ewdls_dist_accuracy_preset(p->plan_level, &acc);
  if (s) return s;
  ewdls_dist_point *pts = malloc(np * sizeof *pts);
  if (!pts) return ewdls_status_set(EWDLS_ENOMEM, "out of memory (%zu H2 points)", np);
  for (size_t i = 0; i < nk; i++)
    for (size_t j = 0; j < nqp; j++)
      for (size_t k = 0; k < nqa; k++) pts[(i * nqp + j) * nqa + k] = (ewdls_dist_point){kd[i], qpar[k], qperp[j]};
  ewdls_dist_plan *plan = NULL;
  gen_step st;
  gen_step_begin(&st);
  int sp = ewdls_dist_plan_alloc_configs(np, pts, &acc, &plan);
  free(pts);
  const int nth = ctx->nthreads > 0 ? ctx->nthreads : 1;
  if (!sp && (sp = run_tasks(PARTS_PER_THREAD * (size_t)nth, nth, weights_task, plan))) ewdls_dist_plan_free(plan);
  if (sp) return sp;
  size_t n;
  const double *z1, *z2, *rho;
  ewdls_dist_plan_configs(plan, &n, &z1, &z2, &rho);
  ewdls_cache_key *keys = malloc(n * sizeof *keys);
  ewdls_cache_value *val = malloc(n * sizeof *val);
  double(*mu)[3][3] = malloc(2 * n * sizeof *mu);
  ewdls_dist_value *hv = malloc(2 * np * sizeof *hv);
  if (!keys || !val || !mu || !hv) {
    s = ewdls_status_set(EWDLS_ENOMEM, "out of memory (%zu H2 samples)", n);
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    const int L = samples_order(z1[i], z2[i], rho[i], p->order);
    keys[i] = samples_key(z1[i], z2[i], rho[i], L, samples_order_lower(L));
  }
  gen_step_end(&st, NULL, "distinct part: plan");
  fprintf(stderr, "ewdls-gen: distinct part: %zu configurations (each with an embedded lower order) for %zu grid points\n",
          n, np);
  if ((s = samples_run(ctx, "distinct part", n, keys, val, complete)) || !*complete) goto done;
  for (size_t i = 0; i < n; i++) {
    memcpy(mu[i], val[i].mu12, sizeof mu[i]);
    memcpy(mu[n + i], val[i].mu12_low, sizeof mu[n + i]);
  }
  gen_step_begin(&st);
  execute_args ea = {plan, n, np, (const double(*)[3][3])mu, hv};
  if ((s = run_tasks(2 * PARTS_PER_THREAD * (size_t)nth, nth, execute_task, &ea))) goto done;
  for (size_t i = 0; i < np; i++) {
    const ewdls_result *h[4] = {&hv[i].par, &hv[i].perp, &hv[i].hi, &hv[i].hr};
    const ewdls_result *l[4] = {&hv[np + i].par, &hv[np + i].perp, &hv[np + i].hi, &hv[np + i].hr};
    for (int c = 0; c < 4; c++) {
      out[c][i] = h[c]->val;
      err[c][i] = h[c]->err + fabs(h[c]->val - l[c]->val);
    }
  }
  gen_step_end(&st, NULL, "distinct part: H2 integrals (both orders)");
  gen_step_begin(&st);
  s = s2_grid(nk, kd, nqp, qperp, nqa, qpar, out[4], err[4]);
  gen_step_end(&st, NULL, "s2_dist");
done:
  ewdls_dist_plan_free(plan);
  free(keys);
  free(val);
  free(mu);
  free(hv);
  return s;
}
