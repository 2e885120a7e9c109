/* test_pair_reuse.c: what the pair solver reuses between configurations
 * (src/mobility/ewdls_pair.h, "Reuse inside a workspace") changes no result.
 *  - history independence: a configuration solved by a fresh workspace and by one that
 *    has solved many others before (height cache full, entries evicted and recomputed)
 *    gives bitwise the same mobility and friction; the generator's output depends on it
 *    (which thread solves which sample is scheduling);
 *  - the self-image blocks and sphere-wall corrections are reused: two configurations
 *    at the same heights hit the height caches (counters), others miss;
 *  - the joint wall + free solve (pair_friction_wall_and_free) equals the two separate
 *    solves PAIR_GEOM_TWO_WALL and PAIR_GEOM_TWO_FREE bitwise;
 *  - a workspace borrowing the two-sphere tables (ewdls_pair_workspace_alloc_shared)
 *    gives bitwise the result of one with its own tables;
 *  - the constructors' convention: a bad order gives EWDLS_EINVAL and *ws = NULL.
 * Bitwise comparisons are the right ones here: every path evaluates the same floating
 * point operations in the same order, so any difference is a reuse bug.
 */
#include <string.h>

#include "ewdls_test.h"
#include "pair_internal.h"

static int same_result(const ewdls_pair_result *a, const ewdls_pair_result *b) {
  return memcmp(a->mu11, b->mu11, sizeof a->mu11) == 0 && memcmp(a->mu12, b->mu12, sizeof a->mu12) == 0 &&
         memcmp(a->mu22, b->mu22, sizeof a->mu22) == 0 && memcmp(a->zeta, b->zeta, sizeof a->zeta) == 0;
}

int main(void) {
  ewdls_status_init();
  const int L = 5;
  ewdls_twosphere_workspace *tw = NULL;
  EWDLS_CHECK(ewdls_twosphere_alloc(0, &tw) == 0, "two-sphere tables: %s", ewdls_status_message());
  ewdls_pair_workspace *fresh = NULL, *used = NULL, *own = NULL;
  EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(L, tw, &used) == 0, "shared workspace");
  EWDLS_CHECK(ewdls_pair_workspace_alloc(L, &own) == 0, "own workspace");
  if (!tw || !used || !own) return ewdls_test_finish();

  /* configurations: near contact, mid-range, far; z1 == z2 and z1 != z2 */
  const double cfg[4][3] = {{1.01, 1.01, 2.01}, {1.5, 2.5, 3.0}, {1.2, 4.0, 0.5}, {4.0, 6.0, 8.0}};
  ewdls_pair_result ref[4];
  for (int c = 0; c < 4; c++) {
    ewdls_pair_workspace_free(fresh);
    EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(L, tw, &fresh) == 0, "fresh workspace");
    EWDLS_CHECK(ewdls_pair_mobility(fresh, cfg[c][0], cfg[c][1], cfg[c][2], NULL, &ref[c]) == 0, "fresh solve %d", c);
    ewdls_pair_result r;
    EWDLS_CHECK(ewdls_pair_mobility(own, cfg[c][0], cfg[c][1], cfg[c][2], NULL, &r) == 0, "own-tables solve");
    EWDLS_CHECK(same_result(&r, &ref[c]), "config %d: borrowed tables differ from own tables", c);
  }

  /* fill the caches past their capacity (PAIR_HCACHE heights), then repeat */
  for (int k = 0; k < PAIR_HCACHE + 10; k++) {
    ewdls_pair_result r;
    const double z = 1.05 + 0.37 * k;
    EWDLS_CHECK(ewdls_pair_mobility(used, z, z + 0.5, 3.0, NULL, &r) == 0, "filling solve %d", k);
  }
  EWDLS_CHECK(used->self_img.n == used->self_img.cap, "self-image cache full: %d of %d", used->self_img.n,
              used->self_img.cap);
  for (int pass = 0; pass < 2; pass++)
    for (int c = 0; c < 4; c++) {
      ewdls_pair_result r;
      EWDLS_CHECK(ewdls_pair_mobility(used, cfg[c][0], cfg[c][1], cfg[c][2], NULL, &r) == 0, "used solve");
      EWDLS_CHECK(same_result(&r, &ref[c]), "config %d, pass %d: result depends on the workspace's history", c,
                  pass);
    }

  /* reuse: same heights, another lateral distance -> both heights hit */
  {
    const unsigned long h0 = used->self_img.hits, w0 = used->wall_exact.hits, m0 = used->self_img.misses;
    const unsigned long o0 = used->one_sol.hits, om0 = used->one_sol.misses;
    ewdls_pair_result r;
    EWDLS_CHECK(ewdls_pair_mobility(used, 1.5, 2.5, 7.0, NULL, &r) == 0, "same heights");
    EWDLS_CHECK(used->self_img.hits == h0 + 2 && used->self_img.misses == m0,
                "self-image blocks reused at known heights: hits +%lu, misses +%lu", used->self_img.hits - h0,
                used->self_img.misses - m0);
    EWDLS_CHECK(used->wall_exact.hits == w0 + 2, "exact one-sphere frictions reused: hits +%lu",
                used->wall_exact.hits - w0);
    EWDLS_CHECK(used->one_sol.hits == o0 + 2 && used->one_sol.misses == om0,
                "one-sphere solutions reused at known heights: hits +%lu, misses +%lu", used->one_sol.hits - o0,
                used->one_sol.misses - om0);
    EWDLS_CHECK(ewdls_pair_mobility(used, 1.5, 9.25, 7.0, NULL, &r) == 0, "new height");
    EWDLS_CHECK(used->self_img.misses == m0 + 1, "one new height, one miss: +%lu", used->self_img.misses - m0);
  }

  /* joint wall + free solve = the two separate solves */
  for (int c = 0; c < 4; c++) {
    double zw[12][12], zf[12][12], sw[12][12], sf[12][12];
    EWDLS_CHECK(pair_friction_wall_and_free(used, cfg[c][0], cfg[c][1], cfg[c][2], zw, zf) == 0, "joint solve");
    EWDLS_CHECK(pair_friction_raw(used, PAIR_GEOM_TWO_WALL, cfg[c][0], cfg[c][1], cfg[c][2], sw) == 0, "wall");
    EWDLS_CHECK(pair_friction_raw(used, PAIR_GEOM_TWO_FREE, cfg[c][0], cfg[c][1], cfg[c][2], sf) == 0, "free");
    EWDLS_CHECK(memcmp(zw, sw, sizeof zw) == 0, "config %d: joint wall friction differs from the wall solve", c);
    EWDLS_CHECK(memcmp(zf, sf, sizeof zf) == 0, "config %d: joint free friction differs from the free solve", c);
  }

  /* constructor convention */
  {
    ewdls_pair_workspace *bad = (ewdls_pair_workspace *)1;
    EWDLS_CHECK(ewdls_pair_workspace_alloc(EWDLS_PAIR_ORDER_MAX + 1, &bad) == EWDLS_EINVAL && bad == NULL,
                "order above the maximum refused, out-pointer NULL");
    bad = (ewdls_pair_workspace *)1;
    EWDLS_CHECK(ewdls_pair_workspace_alloc_shared(4, NULL, &bad) == EWDLS_EINVAL && bad == NULL,
                "NULL tables refused, out-pointer NULL");
  }
  ewdls_pair_workspace_free(fresh);
  ewdls_pair_workspace_free(used);
  ewdls_pair_workspace_free(own);
  ewdls_twosphere_free(tw);
  return ewdls_test_finish();
}
