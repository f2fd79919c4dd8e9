// Pinocchio timing of inverse dynamics, `rnea(model, data, q, v, a)`, to set
// beside `cargo bench --bench inverse_dynamics` (benches/inverse_dynamics.rs)
// in the same run (scripts/pinocchio/rnea_ratio.py interleaves them).
//
// Models: the URDF dumps of urdf_dump.py (Panda and ANYmal C, fixed and
// floating base, Pinocchio's own URDF parser; loaded as urdf_robots_timing.cpp
// does), and the 64-link chain of `kane::models::floating_tree(1, 64)` (a free
// base carrying 64 revolute links, built as chains_aba.cpp does). Each model
// is timed with zero gravity and with g = (0, 0, -9.81) (Pinocchio's
// model.gravity, kane's UniformGravity). Before timing, rnea is checked
// against crba * a + nonLinearEffects (the same quantity by another
// algorithm) to 1e-11.
//
// Input: the dump's q, v and a = its ABA result (the chain: the kane bench's
// state); the timing does not depend on the values. Each variant runs REPS
// repetitions of about BUDGET seconds, the min and median of the per-call
// means are printed (ns).
//
// Usage: rnea_timing BUDGET_S REPS DUMP_FILE...

#include <pinocchio/multibody.hpp>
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
static const char * kMode = "linked build flags (-O3, baseline x86-64; rnea compiled in this TU)";
#else
static const char * kMode = "header-only -march=native";
#endif

static void time_model(const std::string & name, pin::Model & model, const VectorXd & q,
                       const VectorXd & v, const VectorXd & a, double budget, int reps)
{
  for (const double gz : {0.0, -9.81})
  {
    model.gravity.setZero();
    model.gravity.linear()[2] = gz;
    pin::Data data(model);
    const VectorXd tau = pin::rnea(model, data, q, v, a);
    pin::crba(model, data, q);
    Eigen::MatrixXd M = data.M.triangularView<Eigen::Upper>();
    M.triangularView<Eigen::StrictlyLower>() = M.transpose();
    const VectorXd nle = pin::nonLinearEffects(model, data, q, v);
    const double err = (M * a + nle - tau).lpNorm<Eigen::Infinity>() /
                       std::max(1.0, tau.lpNorm<Eigen::Infinity>());
    if (!(err < 1e-11))
    {
      std::printf("%s: CONSISTENCY CHECK FAILED (%.3g)\n", name.c_str(), err);
      std::exit(1);
    }
    if (const char * calls = std::getenv("PIN_CALLS"))
    {
      if (gz != std::atof(std::getenv("PIN_GZ"))) continue;
      const long n = std::atol(calls);
      for (long i = 0; i < n; ++i)
      {
        do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(a.data());
        g_sink = pin::rnea(model, data, q, v, a)[0];
        clobber();
      }
      continue;
    }
    const Stats s = time_it(
      [&] {
        do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(a.data());
        g_sink = pin::rnea(model, data, q, v, a)[0];
        clobber();
      }, budget, reps);
    std::printf("%-24s %6.2f %4d | %9.1f %9.1f\n", name.c_str(), gz, model.nv, s.min_ns,
                s.median_ns);
    std::fflush(stdout);
  }
}

int main(int argc, char ** argv)
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: %s BUDGET_S REPS DUMP_FILE...\n", argv[0]);
    return 2;
  }
  const double budget = std::atof(argv[1]);
  const int reps = std::atoi(argv[2]);
  std::printf("Pinocchio %s rnea, %s; %d repetitions of ~%.2f s; ns per call\n",
              PINOCCHIO_VERSION, kMode, reps, budget);
  std::printf("%-24s %6s %4s | %9s %9s\n", "model", "g_z", "nv", "min", "median");
  for (int k = 3; k < argc; ++k)
  {
    Dump d = load(argv[k]);
    std::string name(argv[k]);
    name = name.substr(name.find_last_of('/') + 1);
    time_model(name, d.model, d.q, d.v, d.a, budget, reps);
  }
  // kane::models::floating_tree(1, 64) and its benchmark state
  // (sample_state; the base velocity here is read in the local frame, which
  // does not change the work) with a_i = 0.3 sin(0.9 i).
  if (std::getenv("PIN_CALLS") && !std::getenv("PIN_CHAIN")) return 0;
  pin::Model chain = build_model(1, 64);
  VectorXd q = VectorXd::Zero(chain.nq), v(chain.nv), a(chain.nv);
  q.head<3>() << 0.1, -0.2, 0.3;
  Eigen::Vector4d quat(0.1, -0.2, 0.3, 0.9);
  quat.normalize();
  q.segment<4>(3) = quat;
  for (int i = 7; i < chain.nq; ++i) q[i] = 0.1 * std::sin(double(i) - 6.0);
  for (int i = 0; i < chain.nv; ++i)
  {
    v[i] = 0.2 * std::cos(double(i));
    a[i] = 0.3 * std::sin(0.9 * double(i));
  }
  time_model("chain64", chain, q, v, a, budget, reps);
  return 0;
}
