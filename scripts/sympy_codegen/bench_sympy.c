/* Timing of the SymPy-generated du/dt of the space robot (space_robot_sympy.c).
 *
 * Build (run_interleaved.sh does this):
 *   gcc -O2 -std=c99 bench_sympy.c space_robot_sympy.c -o bench_sympy -lm
 * The generated function is in its own translation unit (no LTO), so every
 * call is a real call, as a user's would be.
 *
 * Usage: bench_sympy [CALLS_PER_REP [REPS]]   (defaults 1000000 and 11)
 *
 * Each repetition makes CALLS_PER_REP calls that cycle over a ring of RING
 * prepared states (random t in [0, 300], random unit quaternion, speeds in
 * [-3, 3]), so that no input is the same in consecutive calls and nothing can
 * be hoisted out of the loop; every result feeds a sum that is printed, so no
 * call can be dropped. One repetition of CALLS_PER_REP / 10 calls warms up.
 * Prints each repetition's mean ns per call, their min and median, and a
 * final machine-readable line "RESULT sympy median_ns <x>". */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* -DBENCH_KANE_C times the crate's generated C instead (src/models/space_robot/c/
 * space_robot.c, int space_robot_udot(t, q, u, udot), which returns -1 or a failed pivot's
 * index; the status is added to the checksum), with the same harness and states:
 *   gcc -O2 -std=c99 -DBENCH_KANE_C -I src/models/space_robot/c \
 *       scripts/sympy_codegen/bench_sympy.c src/models/space_robot/c/space_robot.c -o bench_kane_c -lm
 * It then prints "RESULT kane_c median_ns <x>", for run_interleaved.sh's EXTRA_CMD. */
#ifdef BENCH_KANE_C
#include "space_robot.h"
#define BENCH_LABEL "kane_c"
#define BENCH_CALL(t, q, u, out) ((double)space_robot_udot((t), (q), (u), (out)))
#else
#include "space_robot_sympy.h"
#define BENCH_LABEL "sympy"
#define BENCH_CALL(t, q, u, out) (space_robot_udot_sympy((t), (q), (u), (out)), 0.0)
#endif

#define RING 16

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* xorshift64*: reproducible states without depending on the C library's rand. */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double uniform(double lo, double hi)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    unsigned long long r = rng_state * 2685821657736338717ULL;
    return lo + (hi - lo) * ((double)(r >> 11) * (1.0 / 9007199254740992.0));
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double ts_[RING], qs_[RING][7], us_[RING][6];

static double run(long calls)
{
    double udot[6];
    double acc = 0.0;
    for (long i = 0; i < calls; ++i) {
        const int k = (int)(i & (RING - 1));
        acc += BENCH_CALL(ts_[k], qs_[k], us_[k], udot);
        acc += udot[0] + udot[3] + udot[5];
    }
    return acc;
}

int main(int argc, char **argv)
{
    const long calls = argc > 1 ? atol(argv[1]) : 1000000;
    const int reps = argc > 2 ? atoi(argv[2]) : 11;
    if (calls <= 0 || reps <= 0 || reps > 1000) {
        fprintf(stderr, "usage: %s [CALLS_PER_REP>0 [REPS in 1..1000]]\n", argv[0]);
        return 2;
    }
    for (int k = 0; k < RING; ++k) {
        ts_[k] = uniform(0.0, 300.0);
        double n = 0.0;
        for (int i = 0; i < 3; ++i) qs_[k][i] = uniform(-7e6, 7e6);
        for (int i = 3; i < 7; ++i) { qs_[k][i] = uniform(-1.0, 1.0); n += qs_[k][i] * qs_[k][i]; }
        n = sqrt(n);
        for (int i = 3; i < 7; ++i) qs_[k][i] /= n;
        for (int i = 0; i < 6; ++i) us_[k][i] = uniform(-3.0, 3.0);
    }
    double sink = run(calls / 10 > 0 ? calls / 10 : 1);
    double ns[1000];
    for (int r = 0; r < reps; ++r) {
        const double t0 = now_ns();
        sink += run(calls);
        ns[r] = (now_ns() - t0) / (double)calls;
    }
    printf("%s: %ld calls x %d reps, ring of %d states; ns per call:", BENCH_LABEL, calls, reps,
           RING);
    for (int r = 0; r < reps; ++r) printf(" %.1f", ns[r]);
    qsort(ns, (size_t)reps, sizeof ns[0], cmp_double);
    printf("\n%s min %.1f ns   median %.1f ns   (checksum %.17g)\n", BENCH_LABEL, ns[0],
           ns[reps / 2], sink);
    printf("RESULT %s median_ns %.2f\n", BENCH_LABEL, ns[reps / 2]);
    return 0;
}
