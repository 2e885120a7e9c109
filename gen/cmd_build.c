/* cmd_build.c: `ewdls-gen build --out FILE`: compute the tables of database schema
 * v2 and write them atomically (docs/database.md, "Contents").  This file holds the
 * arguments and the order of the steps; each step has its own file:
 *   stage_self.c, stage_dist.c  the pair-mobility stages (/self, /h2), through the
 *                               sample cache (samples.h, build_cache.h)
 *   write_*.c                   the stages that write a group (write_stages.h):
 *                               /single_sphere, /g1 + /structure + /moments, /self + /g2, /h2
 *   src/db/ewdls_schema.h       the schema's paths, units and fixed grids
 *   provenance.c, json.c        the "parameters" attribute
 *   cleanup.c                   the temporary file on SIGINT/SIGTERM
 *   shard.c                     --shard I/N
 * The scene (gen/scene.h) says which of them a run computes.  The two pair-mobility
 * stages run first; a shard (--shard I/N) stops after them, leaving its samples in the
 * cache for `ewdls-gen merge`.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "build_cache.h"
#include "cleanup.h"
#include "ewdls_cli.h"
#include "ewdls_db.h"
#include "ewdls_version.h"
#include "gen_commands.h"
#include "mpi_job.h"
#include "provenance.h"
#include "scene.h"
#include "shard.h"
#include "build_paths.h"
#include "stage_dist.h"
#include "stage_self.h"
#include "steps.h"
#include "write_stages.h"

static const char PROG[] = "ewdls-gen build";

/* --order range: the self part's error estimate uses order - 2 and the distinct part's
 * far tier order 4, so 4 is the least meaningful order; 16 is the highest measured in
 * tests/bench/bench_pair.c (errors 1e-12 there, beyond which only time grows). */
#define ORDER_OPT_MIN 4
#define ORDER_OPT_MAX 16

int gen_cmd_build(int argc, char **argv) {
  ewdls_cli_option opts[] = {
      {"out", 1, "FILE", "database to write (replaced atomically when complete)", NULL},
      {"scene", 1, "NAME|FILE", "all (default: the whole database), table1 (only what Table 1 needs) or a scene file",
       NULL},
      {"accuracy", 1, "LEVEL", "draft, standard (default) or high (docs/accuracy.md); smoke for tests", NULL},
      {"order", 1, "L", "multipole order of close pairs instead of the preset's (4..16; docs/generator.md)", NULL},
      {"threads", 1, "N", "OpenMP threads (default 1; results do not depend on N)", NULL},
      {"resume", 0, "", "continue an interrupted run from its checkpoint FILE.ckpt.h5", NULL},
      {"cache", 1, "CACHE", "mobility-sample cache: reused if it exists, updated as the run goes, kept", NULL},
      {"shard", 1, "I/N", "compute only shard I of N of the mobility samples into --cache, write no database", NULL},
      {"dry-run", 0, "", "count the mobility samples by stage and order, time a few, print the estimated cost; "
                         "solve and write nothing", NULL},
  };
  const size_t nopts = sizeof opts / sizeof *opts;
  int s;
  {
    const int r = ewdls_cli_begin(
        argc, argv, PROG, opts, nopts,
        "ewdls-gen build --out FILE [--scene all|table1|FILE] [--accuracy LEVEL] [--order L] [--threads N] [--cache CACHE] "
        "[--shard I/N] [--resume] [--dry-run]",
        "Compute the database tables (single-sphere mobilities, G1, S1, S2_self, the second\n"
        "moments of the diffusion tensor (/moments, docs/derivations/second-cumulant.md), the\n"
        "two-sphere self part Delta(z1), G2, and the distinct parts H2_dist, S2_dist on the\n"
        "(kd, Q_perp d, Q_par d) grid, each with its error estimate) and write them to FILE\n"
        "through a temporary file renamed on success.  Pair mobilities are cached by\n"
        "configuration, multipole order and solver version; shards of the sample list\n"
        "(--shard) fill separate caches that `ewdls-gen merge` joins exactly.  Progress on stderr.");
    if (r >= 0) return r;
  }
  const char *out = ewdls_cli_value(opts, nopts, "out");
  const char *cache_opt = ewdls_cli_value(opts, nopts, "cache"), *shard_opt = ewdls_cli_value(opts, nopts, "shard");
  int shard_i = 0, shard_n = 1;
  if (shard_opt && (s = gen_shard_parse(shard_opt, &shard_i, &shard_n))) return ewdls_cli_fail(PROG, s);
  if (shard_opt && !cache_opt) {
    ewdls_status_set(EWDLS_EINVAL, "--shard: needs --cache CACHE (where the shard's samples go)");
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  const int dry = ewdls_cli_value(opts, nopts, "dry-run") != NULL;
  if (dry && (shard_opt || ewdls_cli_value(opts, nopts, "resume") || gen_mpi_size() > 1)) {
    ewdls_status_set(EWDLS_EINVAL, "--dry-run: not with --shard, --resume or several MPI ranks (it solves nothing)");
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  if (!out && !shard_opt && !dry) {
    ewdls_status_set(EWDLS_EINVAL, "--out: required");
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  /* the paths are rank 0's alone (mpi_job.h): another node need not see them */
  if (gen_mpi_rank() == 0 && !dry && (s = gen_build_check_paths(out, cache_opt, shard_n))) return ewdls_cli_fail(PROG, s);
  const char *acc = ewdls_cli_value(opts, nopts, "accuracy");
  const stage_self_preset *preset = stage_self_preset_find(acc ? acc : "standard");
  const stage_dist_preset *dpreset = stage_dist_preset_find(acc ? acc : "standard");
  if (!preset || !dpreset) {
    char shown[64];
    ewdls_cli_printable(acc, shown, sizeof shown);
    ewdls_status_set(EWDLS_EINVAL, "--accuracy: '%s' is not one of draft, standard, high, smoke", shown);
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  /* --order: the presets' multipole order replaced, their rules kept (to measure the
   * truncation error at fixed quadrature, docs/accuracy.md); recorded in the provenance */
  stage_self_preset self_p = *preset;
  stage_dist_preset dist_p = *dpreset;
  if (ewdls_cli_value(opts, nopts, "order")) {
    double L;
    if ((s = ewdls_cli_parse_bounded("--order", ewdls_cli_value(opts, nopts, "order"), ORDER_OPT_MIN, ORDER_OPT_MAX,
                                     0, &L)))
      return ewdls_cli_fail(PROG, s);
    if (L != floor(L)) {
      ewdls_status_set(EWDLS_EINVAL, "--order: %g is not a whole number", L);
      return ewdls_cli_fail(PROG, EWDLS_EINVAL);
    }
    self_p.order = dist_p.order = (int)L;
  }
  preset = &self_p;
  dpreset = &dist_p;
  double th = 1;
  if (ewdls_cli_value(opts, nopts, "threads") &&
      (s = ewdls_cli_parse_bounded("--threads", ewdls_cli_value(opts, nopts, "threads"), 1, 256, 0, &th)))
    return ewdls_cli_fail(PROG, s);
  if (th != floor(th)) {
    ewdls_status_set(EWDLS_EINVAL, "--threads: %g is not a whole number", th);
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  gen_scene sc;
  if ((s = gen_scene_load(ewdls_cli_value(opts, nopts, "scene"), &sc))) {
    char m[600];
    snprintf(m, sizeof m, "%s", ewdls_status_message());
    ewdls_status_set(EWDLS_EINVAL, "--scene: %s", m);
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  char ckpt[4096];
  if (snprintf(ckpt, sizeof ckpt, "%s.ckpt.h5", out ? out : "") >= (int)sizeof ckpt) {
    gen_scene_free(&sc);
    ewdls_status_set(EWDLS_EINVAL, "--out: path too long");
    return ewdls_cli_fail(PROG, EWDLS_EINVAL);
  }
  const int resume = ewdls_cli_value(opts, nopts, "resume") != NULL;
  /* under MPI, rank 0 owns every file (mpi_job.h) */
  const int owner = gen_mpi_rank() == 0;
  if (owner && resume && out && (s = gen_build_remove_stale(out, ckpt))) {
    gen_scene_free(&sc);
    return ewdls_cli_fail(PROG, s);
  }
  samples_dry dry_report = {.nrow = 0};
  /* a dry run reads --cache (to count what is there) and writes nothing */
  samples_ctx ctx = {NULL, dry ? NULL : cache_opt ? cache_opt : ckpt, (int)th, shard_i, shard_n, 0, 0,
                     dry ? &dry_report : NULL, {0, 0.0, 0.0}, NULL};
  ewdls_db_writer *w = NULL;
  double *gap = NULL, *dself = NULL, *hbuf = NULL;
  char *params = NULL;
  int complete = 1, c2 = 1;
  gen_kd_values g1v = {0}, g2v = {0};
  /* the time of every step on stderr (steps.h), the steps between the stages too */
  gen_step st;
  gen_steps_start();
  gen_step_begin(&st);
  if ((s = gen_build_cache_open(cache_opt ? cache_opt : ckpt, cache_opt != NULL, owner && (cache_opt || resume),
                                  &ctx.cache)))
    goto fail;
  gen_step_end(&st, NULL, "cache load");
  /* 1. the pair-mobility stages */
  const size_t nh = sc.nkd * sc.nqperp * sc.nqpar;
  if (sc.g2) {
    gap = stage_self_gaps(preset);
    dself = malloc(4 * preset->ngap * sizeof *dself);
    if (!gap || !dself) { s = ewdls_status_set(EWDLS_ENOMEM, "out of memory"); goto fail; }
    const size_t n = preset->ngap;
    if ((s = stage_self_run(preset, gap, &ctx, dself, dself + n, dself + 2 * n, dself + 3 * n, &complete))) goto fail;
  }
  double *hval[5], *herr[5];
  if (nh) {
    if (!(hbuf = malloc(10 * nh * sizeof *hbuf))) { s = ewdls_status_set(EWDLS_ENOMEM, "out of memory"); goto fail; }
    for (int c = 0; c < 5; c++) hval[c] = hbuf + (size_t)c * nh, herr[c] = hbuf + (size_t)(5 + c) * nh;
    if ((s = stage_dist_run(dpreset, sc.nkd, sc.kd, sc.nqperp, sc.qperp, sc.nqpar, sc.qpar, &ctx, hval, herr, &c2)))
      goto fail;
  }
  if (dry) {
    samples_dry_print(&dry_report, (int)th);
    gen_steps_total();
    goto done;
  }
  /* Whether the tables follow, rank 0's decision for every rank: not after a shard or
   * incomplete samples (a shard writes a database only if it completes the set and has
   * --out). */
  double go = owner && complete && c2 && out ? 1.0 : 0.0;
  if (gen_mpi_bcast(&go, 1)) { s = ewdls_status_set(EWDLS_EFAILED, "MPI failed (a rank was lost)"); goto fail; }
  if (owner && (shard_n > 1 || !complete || !c2) && (s = samples_save_wait(&ctx))) goto fail;
  if (owner && (shard_n > 1 || !complete || !c2))
    fprintf(stderr,
            "ewdls-gen build: shard %d/%d: %zu samples computed, %zu reused; cache %s holds %zu.\n"
            "  Merge the shards' caches with `ewdls-gen merge --out ALL CACHE...`, then run build --cache ALL.\n",
            shard_i, shard_n, ctx.computed, ctx.reused, ctx.save_path, ewdls_cache_size(ctx.cache));
  if (go == 0.0) goto done;
  /* 2. the kd stages (G1 + moments, G2) on every rank: the self part's result is rank 0's */
  if (sc.g2 && gen_mpi_bcast(dself, 4 * preset->ngap)) {
    s = ewdls_status_set(EWDLS_EFAILED, "MPI failed (a rank was lost)");
    goto fail;
  }
  gen_step_begin(&st);
  if (sc.g1 && (s = gen_g1_compute((int)th, &sc, &g1v))) goto fail;
  if (sc.g1) gen_step_end(&st, NULL, "%s", sc.moments ? "g1+moments" : "g1");
  if (sc.g2) {
    const size_t n = preset->ngap;
    double *const d[4] = {dself, dself + n, dself + 2 * n, dself + 3 * n};
    gen_step_begin(&st);
    if ((s = gen_g2_compute((int)th, preset, gap, d, &g2v))) goto fail;
    gen_step_end(&st, NULL, "g2");
  }
  if (!owner) goto done; /* a worker rank: its samples and kd rows went to rank 0 */
  /* 3. the tables, once the last stage's final cache save (in the background since) is
   * done: a failed save fails the run before its database, as it did before */
  if ((s = samples_save_wait(&ctx))) goto fail;
  gen_step_begin(&st);
  if ((s = gen_provenance_json(&sc, preset, dpreset, &params))) goto fail;
  if ((s = ewdls_db_writer_alloc(out, &w))) goto fail;
  gen_cleanup_install(ewdls_db_writer_temp_path(w));
  if ((s = ewdls_db_writer_set_provenance(w, "ewdls-gen", EWDLS_VERSION, EWDLS_GIT_COMMIT, params))) goto fail;
  gen_step_end(&st, NULL, "write: open, provenance");
  gen_step_begin(&st);
  if (sc.single_sphere && (s = gen_write_single_sphere(w))) goto fail;
  if (sc.single_sphere) gen_step_end(&st, NULL, "write /single_sphere (computed here)");
  gen_step_begin(&st);
  if (sc.g1 && (s = gen_write_g1(w, &sc, &g1v))) goto fail;
  if (sc.g1) gen_step_end(&st, NULL, "write /g1, /structure%s", sc.moments ? ", /moments" : "");
  if (sc.g2) {
    const size_t n = preset->ngap;
    double *const d[4] = {dself, dself + n, dself + 2 * n, dself + 3 * n};
    gen_step_begin(&st);
    if ((s = gen_write_self_g2(w, preset, gap, d, &g2v))) goto fail;
    gen_step_end(&st, NULL, "write /self, /g2");
  }
  gen_step_begin(&st);
  if (nh && (s = gen_write_h2(w, &sc, hval, herr))) goto fail;
  if (nh) gen_step_end(&st, NULL, "write /h2");
  gen_step_begin(&st);
  if ((s = ewdls_db_writer_commit(w))) goto fail;
  gen_cleanup_clear();
  ewdls_db_writer_free(w);
  w = NULL;
  gen_step_end(&st, NULL, "write: commit (flush, fsync, read back, rename)");
  if (!cache_opt) remove(ckpt); /* the database is complete: nothing left to resume */
  gen_steps_total();
  fprintf(stderr, "ewdls-gen build: wrote %s (%zu mobility samples computed, %zu reused)\n", out, ctx.computed,
          ctx.reused);
done: /* s == 0 on every path that jumps here; fail: s set */
fail:
  {
    /* never free the cache under a save still running; a failure's message stays */
    char keep[600];
    snprintf(keep, sizeof keep, "%s", ewdls_status_message());
    const int sw = samples_save_wait(&ctx);
    if (!s) s = sw;
    else if (sw) ewdls_status_set(s, "%s", keep);
  }
  gen_cleanup_clear();
  ewdls_db_writer_free(w); /* an uncommitted writer removes its temporary file */
  gen_kd_values_free(&g1v);
  gen_kd_values_free(&g2v);
  ewdls_cache_free(ctx.cache);
  gen_scene_free(&sc);
  free(gap), free(dself), free(hbuf), free(params);
  return s ? ewdls_cli_fail(PROG, s) : 0;
}
