/* samples.c: see samples.h. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "samples.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "ewdls_pair.h"
#include "ewdls_version.h"
#include "mpi_job.h"
#include "progress.h"
#include "samples_solve.h"

/* The cache is rewritten at most every SAVE_INTERVAL seconds, and at most once per
 * SAVE_RATIO times the duration of the last save, so saving costs < 5% of the run; the
 * first checkpoint comes FIRST_SAVE seconds into a stage, so that a run killed in its
 * first seconds keeps what it computed. */
#define SAVE_INTERVAL 10.0
#define SAVE_RATIO 20.0
#define FIRST_SAVE 2.0
/* Samples solved between two serial steps (inserting, progress, saving): enough to
 * keep the threads busy (each solve takes 2-150 ms), few enough that a checkpoint is
 * due at most 32 x 150 ms = 4.8 s (one thread) after its time has come. */
#define CHUNK 32

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int samples_save(samples_ctx *ctx) {
  if (!ctx->save_path) return EWDLS_SUCCESS;
  /* merged with the samples other runs saved there meanwhile, under the cache lock */
  return ewdls_cache_update(ctx->cache, ctx->save_path, "ewdls-gen", EWDLS_VERSION, EWDLS_GIT_COMMIT);
}

/* The stage-final save in the background (samples.h). */
struct samples_bg {
  pthread_t thread;
  samples_ctx *ctx;
  char stage[32];
  int status;
  char msg[600]; /* the save's message (status messages are per thread) */
  double wall, cpu; /* the save's own time: monotonic, and this thread's CPU */
};

static double thread_cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *bg_save(void *arg) {
  struct samples_bg *b = arg;
  const double w0 = now(), c0 = thread_cpu();
  b->status = samples_save(b->ctx);
  if (b->status) snprintf(b->msg, sizeof b->msg, "%s", ewdls_status_message());
  b->wall = now() - w0;
  b->cpu = thread_cpu() - c0;
  return NULL;
}

/* Start the final save of `stage` in the background; saved at once if no thread can be
 * started. */
static int save_start(samples_ctx *ctx, const char *stage) {
  if (!ctx->save_path) return EWDLS_SUCCESS;
  struct samples_bg *b = calloc(1, sizeof *b);
  if (b) {
    b->ctx = ctx;
    snprintf(b->stage, sizeof b->stage, "%s", stage);
    if (pthread_create(&b->thread, NULL, bg_save, b) == 0) {
      ctx->bg = b;
      return EWDLS_SUCCESS;
    }
    free(b);
  }
  gen_step st;
  gen_step_begin(&st);
  const int s = samples_save(ctx);
  gen_step_end(&st, NULL, "%s: final cache save", stage);
  return s;
}

int samples_save_wait(samples_ctx *ctx) {
  struct samples_bg *b = ctx->bg;
  if (!b) return EWDLS_SUCCESS;
  gen_step st;
  gen_step_begin(&st);
  pthread_join(b->thread, NULL);
  ctx->bg = NULL;
  gen_step_end(&st, NULL, "%s: waiting for its final cache save", b->stage);
  gen_step_print_background(b->wall, b->cpu, "%s: final cache save", b->stage);
  const int s = b->status;
  if (s) ewdls_status_set(s, "%s", b->msg);
  free(b);
  return s;
}

/* Tiers (units a), from the convergence of the solver (docs/hydrodynamics.md and
 * `ewdls-gen mobility --order`): with both spheres at least FAR_Z above the wall and
 * at least FAR_S apart, order 4 leaves errors of 5e-9 in mu12 (the (4, 6, 8)
 * configuration of tests/bench/bench_pair.c); well separated spheres nearer the wall
 * keep a relative error of ~1e-3 at order 4 and ~3e-4 at order 6 (the near-wall
 * sphere's own multipoles), so they get L - 2 (at least 4). */
#define FAR_S 6.0
#define FAR_Z 3.0
#define ORDER_FAR 4

int samples_order(double z1, double z2, double rho, int L) {
  const double dz = z2 - z1, s = sqrt(rho * rho + dz * dz), zmin = fmin(z1, z2);
  if (s < FAR_S) return L;
  if (zmin >= FAR_Z) return L < ORDER_FAR ? L : ORDER_FAR;
  return L - 2 < ORDER_FAR ? (L < ORDER_FAR ? L : ORDER_FAR) : L - 2;
}

int samples_order_lower(int L) { return L <= ORDER_FAR ? (L > 1 ? L - 1 : 1) : L - 2; }

int samples_solver_init(samples_solver *sv, int nthreads) {
  sv->nthreads = nthreads;
  sv->msg[0] = '\0';
  sv->tw = NULL;
  sv->ws = calloc((size_t)nthreads * (EWDLS_PAIR_ORDER_MAX + 1), sizeof *sv->ws);
  return sv->ws ? EWDLS_SUCCESS : ewdls_status_set(EWDLS_ENOMEM, "out of memory (pair workspaces)");
}

/* The two-sphere tables (about 1 s) once, before any thread needs them: every pair
 * workspace borrows them, so that creating one costs only its grid and FFTW plan. */
static int solver_tables(samples_solver *sv) {
  return sv->tw ? EWDLS_SUCCESS : ewdls_twosphere_alloc(0, &sv->tw);
}

void samples_solver_free(samples_solver *sv) {
  if (!sv->ws) return;
  for (size_t i = 0; i < (size_t)sv->nthreads * (EWDLS_PAIR_ORDER_MAX + 1); i++) ewdls_pair_workspace_free(sv->ws[i]);
  free(sv->ws);
  sv->ws = NULL;
  ewdls_twosphere_free(sv->tw);
  sv->tw = NULL;
}

int samples_solve(samples_solver *sv, const ewdls_cache_key *keys, const size_t *idx, size_t m,
                  ewdls_cache_value *out) {
  int status = m ? solver_tables(sv) : EWDLS_SUCCESS;
  if (status) return status;
#pragma omp parallel for schedule(dynamic, 1) num_threads(sv->nthreads)
  for (long t = 0; t < (long)m; t++) {
    int tid = 0;
#ifdef _OPENMP
    tid = omp_get_thread_num();
#endif
    const ewdls_cache_key *k = &keys[idx[t]];
    ewdls_pair_workspace **w = &sv->ws[(size_t)tid * (EWDLS_PAIR_ORDER_MAX + 1) + (size_t)k->order];
    int s = EWDLS_SUCCESS;
    if (!*w) {
      /* FFTW planning is not thread-safe; with the shared tables a workspace takes
       * milliseconds to plan, so the lock costs nothing */
#pragma omp critical(ewdls_fftw_plan)
      s = ewdls_pair_workspace_alloc_shared(k->order, sv->tw, w);
    }
    ewdls_pair_result r, rl;
    const ewdls_pair_options o = {k->wall_only ? EWDLS_PAIR_LUB_WALL : EWDLS_PAIR_LUB_ALL, 1};
    if (!s && k->order_low)
      s = ewdls_pair_mobility_embedded(*w, k->z1, k->z2, k->rho, &o, k->order_low, &r, &rl);
    else if (!s)
      s = ewdls_pair_mobility(*w, k->z1, k->z2, k->rho, &o, &r);
    if (s) {
#pragma omp critical(ewdls_samples_status)
      if (!status) {
        status = s;
        snprintf(sv->msg, sizeof sv->msg, "pair mobility at z1 = %.17g, z2 = %.17g, rho = %.17g, order %d (lower %d): %s",
                 k->z1, k->z2, k->rho, k->order, k->order_low, ewdls_status_message());
      }
      continue;
    }
    ewdls_cache_value *v = &out[idx[t]];
    memset(v, 0, sizeof *v);
    memcpy(v->dmu11, r.dmu11, sizeof r.dmu11);
    memcpy(v->mu12, r.mu12, sizeof r.mu12);
    if (k->order_low) {
      memcpy(v->dmu11_low, rl.dmu11, sizeof rl.dmu11);
      memcpy(v->mu12_low, rl.mu12, sizeof rl.mu12);
    }
  }
  if (status) return ewdls_status_set(status, "%s", sv->msg);
  return EWDLS_SUCCESS;
}

void samples_owner_start(samples_owner *o, samples_ctx *ctx, const char *stage, size_t ntodo) {
  o->ctx = ctx;
  o->done = 0;
  progress_start(&o->pr, stage, ntodo);
  o->last_save = now() - (SAVE_INTERVAL - FIRST_SAVE);
  o->save_cost = 0.0;
}

int samples_owner_add(samples_owner *o, const ewdls_cache_key *keys, const size_t *idx, size_t m,
                      const ewdls_cache_value *out) {
  int status = EWDLS_SUCCESS;
  for (size_t t = 0; t < m && !status; t++) status = ewdls_cache_insert(o->ctx->cache, &keys[idx[t]], &out[idx[t]]);
  if (status) return status;
  o->ctx->computed += m;
  o->done += m;
  progress_update(&o->pr, o->done, NULL);
  const double t = now();
  if (o->ctx->save_path && t - o->last_save > SAVE_INTERVAL && t - o->last_save > SAVE_RATIO * o->save_cost) {
    gen_step st;
    gen_step_begin(&st);
    status = samples_save(o->ctx);
    gen_step_add(&st, &o->ctx->saves);
    o->last_save = now();
    o->save_cost = o->last_save - t;
  }
  return status;
}

void samples_owner_finish(samples_owner *o) { progress_finish(&o->pr); }

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Calibration of the dry run: DRY_WINDOWS runs of DRY_RUN consecutive samples, spread
 * evenly over the samples to solve of one order (consecutive, because the real run
 * solves neighbours of one height group together and reuses their per-height blocks,
 * src/mobility/ewdls_pair.h; spread, because close pairs cost ~100x far ones). */
#define DRY_WINDOWS 8
#define DRY_RUN 4

static int dry_run(samples_ctx *ctx, const char *stage, const ewdls_cache_key *keys, const size_t *todo, size_t ntodo,
                   size_t n, samples_solver *sv) {
  samples_dry *d = ctx->dry;
  int orders[EWDLS_PAIR_ORDER_MAX + 1] = {0};
  for (size_t t = 0; t < ntodo; t++) orders[keys[todo[t]].order]++;
  size_t *sel = malloc(DRY_WINDOWS * DRY_RUN * sizeof *sel);
  if (!sel) return ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  ewdls_cache_value *tmp = malloc(n * sizeof *tmp);
  size_t *mine = malloc((ntodo ? ntodo : 1) * sizeof *mine);
  int s = tmp && mine ? EWDLS_SUCCESS : ewdls_status_set(EWDLS_ENOMEM, "out of memory");
  for (int L = EWDLS_PAIR_ORDER_MAX; L >= 1 && !s; L--) {
    if (!orders[L]) continue;
    if (d->nrow >= SAMPLES_DRY_ROWS) break;
    samples_dry_row *r = &d->row[d->nrow++];
    snprintf(r->stage, sizeof r->stage, "%s", stage);
    r->order = L;
    r->todo = 0;
    for (size_t t = 0; t < ntodo; t++)
      if (keys[todo[t]].order == L) mine[r->todo++] = todo[t];
    r->n = r->cached = 0;
    for (size_t i = 0; i < n; i++)
      if (keys[i].order == L) r->n++;
    r->cached = r->n - r->todo;
    size_t m = 0;
    for (int w = 0; w < DRY_WINDOWS; w++) {
      const size_t start = r->todo * (size_t)w / DRY_WINDOWS;
      for (int k = 0; k < DRY_RUN && start + (size_t)k < r->todo; k++)
        if (m == 0 || sel[m - 1] < mine[start + (size_t)k]) sel[m++] = mine[start + (size_t)k];
    }
    /* the workspace's set-up (first solve) is not a per-sample cost */
    double t0 = cpu_now();
    if ((s = samples_solve(sv, keys, sel, 1, tmp))) break;
    d->setup_sec += cpu_now() - t0;
    t0 = cpu_now();
    if ((s = samples_solve(sv, keys, sel, m, tmp))) break;
    r->ncal = m;
    r->sec_per_sample = (cpu_now() - t0) / (double)m;
  }
  free(sel);
  free(tmp);
  free(mine);
  return s;
}

void samples_dry_print(const samples_dry *d, int nthreads) {
  printf("%-14s %5s %10s %10s %10s %12s %10s\n", "stage", "order", "samples", "cached", "to_solve", "ms_per_solve",
         "cpu_s");
  double total = d->setup_sec;
  size_t ntot = 0;
  for (int i = 0; i < d->nrow; i++) {
    const samples_dry_row *r = &d->row[i];
    const double cpu = r->sec_per_sample * (double)r->todo;
    total += cpu;
    ntot += r->todo;
    printf("%-14s %5d %10zu %10zu %10zu %12.3f %10.1f\n", r->stage, r->order, r->n, r->cached, r->todo,
           1e3 * r->sec_per_sample, cpu);
  }
  printf("%-14s %5s %10s %10s %10zu %12s %10.1f\n", "total", "", "", "", ntot, "", total);
  printf("# estimated mobility-sample time: %.0f s CPU, %.0f s wall on %d thread%s (set-up %.1f s included;\n"
         "# calibrated on %d x %d consecutive samples per order, one thread; the integral stages are not included)\n",
         total, total / nthreads, nthreads, nthreads == 1 ? "" : "s", d->setup_sec, DRY_WINDOWS, DRY_RUN);
}

int samples_run(samples_ctx *ctx, const char *stage, size_t n, const ewdls_cache_key *keys, ewdls_cache_value *out,
                int *complete) {
  int ws = samples_save_wait(ctx); /* the previous stage's final save: the cache is ours again */
  if (ws) return ws;
  size_t *todo = malloc((n ? n : 1) * sizeof *todo), ntodo = 0, navail = 0;
  samples_solver sv;
  int status = samples_solver_init(&sv, ctx->nthreads);
  if (!todo || status) {
    free(todo);
    samples_solver_free(&sv);
    return ewdls_status_set(EWDLS_ENOMEM, "out of memory (%zu samples)", n);
  }
  gen_step st;
  gen_step_begin(&st);
  /* Under MPI only rank 0 has the cache; the other ranks learn their work from it. */
  if (gen_mpi_rank() == 0)
    for (size_t i = 0; i < n; i++) {
      if (ewdls_cache_lookup(ctx->cache, &keys[i], &out[i])) navail++;
      else if ((int)(i % (size_t)ctx->shard_n) == ctx->shard_i) todo[ntodo++] = i;
    }
  ctx->reused += navail;
  gen_step_end(&st, NULL, "%s: cache lookup", stage);
  if (navail)
    fprintf(stderr, "ewdls-gen: %s: %zu of %zu mobility samples from the cache, %zu to compute%s\n", stage, navail,
            n, ntodo, ctx->shard_n > 1 ? " in this shard" : "");
  if (ctx->dry) {
    const int nth = sv.nthreads;
    sv.nthreads = 1; /* calibrate one thread */
    gen_step_begin(&st);
    status = dry_run(ctx, stage, keys, todo, ntodo, n, &sv);
    gen_step_end(&st, NULL, "%s: dry-run calibration", stage);
    sv.nthreads = nth;
    samples_solver_free(&sv);
    free(todo);
    *complete = 0;
    return status;
  }
  ctx->saves = (gen_step_sum){0, 0.0, 0.0};
  gen_step_begin(&st);
  if (gen_mpi_size() > 1) {
    status = samples_run_mpi(ctx, stage, n, keys, out, todo, ntodo, &sv);
  } else {
    samples_owner o;
    samples_owner_start(&o, ctx, stage, ntodo);
    for (size_t c0 = 0; c0 < ntodo && !status; c0 += CHUNK) {
      const size_t m = c0 + CHUNK < ntodo ? CHUNK : ntodo - c0;
      if (!(status = samples_solve(&sv, keys, todo + c0, m, out))) status = samples_owner_add(&o, keys, todo + c0, m, out);
    }
    samples_owner_finish(&o);
  }
  gen_step_end(&st, &ctx->saves, "%s: solve", stage);
  gen_step_print_sum(&ctx->saves, "%s: periodic cache saves", stage);
  char msg[600];
  snprintf(msg, sizeof msg, "%s", ewdls_status_message());
  /* a job of several ranks saves its finished samples also after a failure (a rank
   * that died, docs/generator.md "On a cluster") */
  if (gen_mpi_rank() == 0 && !status) {
    status = save_start(ctx, stage); /* in the background: nothing inserts until the next stage */
  } else if (gen_mpi_rank() == 0 && gen_mpi_size() > 1) {
    samples_save(ctx); /* the samples of the ranks that finished, now: the job is ending */
    ewdls_status_set(status, "%s", msg);
  }
  samples_solver_free(&sv);
  free(todo);
  /* a rank other than 0 holds no results: its stages skip their reductions */
  *complete = gen_mpi_rank() == 0 && navail + ntodo == n;
  return status;
}
