/* stage_self.h: the generator stage configurations -> pair mobilities -> Delta(z1). */
#ifndef STAGE_SELF_H
#define STAGE_SELF_H

#include <stddef.h>

#include "ewdls_self.h"
#include "samples.h"

/* One accuracy preset (docs/accuracy.md): multipole order and quadrature sizes; the
 * error estimate compares with the coarse rule at the same order (quadrature), at order - 2
 * and at order + 4 (truncation; gen/stage_self.c). */
typedef struct {
  const char *name;
  int order;
  ewdls_self_rule_size fine, coarse;
  /* gap grid points: log [1e-4, 0.5], uniform (0.5, 2], uniform (2, 10], log (10, 200] */
  size_t nnear, nmid1, nmid2, nfar;
  size_t ngap; /* their sum */
} stage_self_preset;

/* "draft", "standard", "high"; NULL if unknown. */
const stage_self_preset *stage_self_preset_find(const char *name);

/* The gap grid of a preset (ngap increasing points, docs/derivations/self-part.md); malloc'd. */
double *stage_self_gaps(const stage_self_preset *p);

/* Delta_par, Delta_perp and their error estimates at every gap (arrays of ngap).  The
 * mobility samples come from samples_run (cache, threads, shard); *complete = 0 if a
 * shard left some out (then the outputs are not set).  Bitwise independent of the
 * thread count and of the shard split (sums run in a fixed order). */
int stage_self_run(const stage_self_preset *p, const double *gaps, samples_ctx *ctx, double *dpar, double *dperp,
                   double *epar, double *eperp, int *complete);

#endif
