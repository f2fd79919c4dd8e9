// Pinocchio timing of forward dynamics on the scaling models of issue 11:
// a free-floating base carrying serial chains of N = 1, 2, 4, ..., 64 links,
// and the same base carrying 4 limbs of 6 links. The models are the ones of
// `kane::models::floating_tree` (see README.md beside this file):
//   base   5 kg cuboid 0.4 x 0.4 x 0.4 m on a free-flyer joint;
//   link   1 kg solid cylinder, radius 0.02 m, length 0.3 m along its x axis,
//          centre of mass at (0.15, 0, 0);
//   joints revolute, axes cycling z, y, x along each limb; the first joint of
//          limb l sits at Rz(l pi/2) (0.2, 0, 0) rotated by Rz(l pi/2), the
//          next ones at (0.3, 0, 0) of the previous link; zero gravity.
//
// Variants timed per model:
//   (a) aba(model, data, q, v, tau)
//   (b) crba + nonLinearEffects + cholesky::decompose + cholesky::solve
//       (Pinocchio's tree-sparse LDLt of the mass matrix)
// Both are checked against each other before timing.

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "timing_common.hpp"

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
static const char * kMode = "linked libpinocchio_default (explicit instantiations)";
#else
static const char * kMode = "header-only (all algorithms compiled in this TU)";
#endif

int main(int argc, char ** argv)
{
  const double budget = argc > 1 ? std::atof(argv[1]) : 0.1;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 7;
  std::printf("Pinocchio %s, mode: %s; %d repetitions of ~%.2f s each\n", PINOCCHIO_VERSION,
              kMode, reps, budget);
  std::printf("%-10s %4s %14s %14s %14s %14s\n", "model", "nv", "aba min", "aba median",
              "crba+chol min", "crba+chol med");
  struct Case { const char * name; int limbs, links; };
  const Case cases[] = {{"chain/1", 1, 1},   {"chain/2", 1, 2},   {"chain/4", 1, 4},
                        {"chain/8", 1, 8},   {"chain/16", 1, 16}, {"chain/32", 1, 32},
                        {"chain/64", 1, 64}, {"tree/4x6", 4, 6}};
  // Warm-up: 0.2 s of the first model's calls before anything is timed, so
  // that the first model is not timed while the core is still ramping up its
  // clock (kane's floating_tree_loop does the same).
  {
    const pin::Model model = build_model(1, 1);
    pin::Data data(model);
    const VectorXd q = pin::neutral(model), v = VectorXd::Zero(model.nv), tau = v;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 0.2)
    {
      do_not_optimize(q.data());
      g_sink = pin::aba(model, data, q, v, tau)[0];
      clobber();
    }
  }
  for (const Case & c : cases)
  {
    const pin::Model model = build_model(c.limbs, c.links);
    pin::Data data(model);
    VectorXd q(model.nq), v(model.nv), tau = VectorXd::Zero(model.nv);
    Eigen::Vector4d quat(0.1, -0.2, 0.3, 0.9);  // x y z w
    quat.normalize();
    q.head<3>() << 0.1, -0.2, 0.3;
    q.segment<4>(3) = quat;
    for (int i = 7; i < model.nq; ++i) q[i] = 0.1 * std::sin(double(i - 6));
    for (int i = 0; i < model.nv; ++i) v[i] = 0.2 * std::cos(double(i));

    auto crba_chol = [&]() -> const VectorXd & {
      pin::crba(model, data, q);
      pin::nonLinearEffects(model, data, q, v);
      data.ddq = tau - data.nle;
      pin::cholesky::decompose(model, data);
      pin::cholesky::solve(model, data, data.ddq);
      return data.ddq;
    };
    const VectorXd a = pin::aba(model, data, q, v, tau);
    const VectorXd b = crba_chol();
    const double diff = (a - b).norm() / std::max(1.0, a.norm());
    if (!(diff < 1e-9))
    {
      std::printf("%s: CONSISTENCY CHECK FAILED (|aba - crba| / |aba| = %.3g)\n", c.name, diff);
      return 1;
    }
    const Stats sa = time_it(
      [&] {
        do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(tau.data());
        const VectorXd & r = pin::aba(model, data, q, v, tau);
        g_sink = r[model.nv - 1];
        clobber();
      }, budget, reps);
    const Stats sb = time_it(
      [&] {
        do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(tau.data());
        const VectorXd & r = crba_chol();
        g_sink = r[model.nv - 1];
        clobber();
      }, budget, reps);
    std::printf("%-10s %4d %11.1f ns %11.1f ns %11.1f ns %11.1f ns   (check %.1e)\n", c.name,
                model.nv, sa.min_ns, sa.median_ns, sb.min_ns, sb.median_ns, diff);
    std::fflush(stdout);
  }
  return 0;
}
