// Pinocchio timing of the derivatives of the forward dynamics,
// `computeABADerivatives(model, data, q, v, tau)` (ddq_dq, ddq_dv, Minv), to
// set beside `cargo bench --bench derivatives` (benches/derivatives.rs,
// `udot_derivatives`) in the same run (scripts/pinocchio/aba_derivatives_ratio.py
// interleaves them).
//
// Models: the URDF dumps of urdf_dump.py (Panda and ANYmal C, fixed and
// floating base, Pinocchio's own URDF parser; loaded as urdf_robots_timing.cpp
// does), and the 64-link chain of `kane::models::floating_tree(1, 64)` (a free
// base carrying 64 revolute links, built as chains_aba.cpp does). Each model
// is timed with g = (0, 0, -9.81) (Pinocchio's model.gravity, kane's
// UniformGravity). Before timing, the results are checked against other
// algorithms: data.ddq against aba and data.Minv against the inverse of
// crba's M to 1e-6 relative, and ddq_dv, ddq_dq against central differences
// of aba (along pin::integrate for q, h = 1e-6) to 1e-3 relative.
//
// Input: the dump's q, v and tau = rnea(q, v, the dump's a); the timing does
// not depend on the values. Each variant runs REPS repetitions of about
// BUDGET seconds, the min and median of the per-call means are printed (ns).
//
// Usage: aba_derivatives_timing BUDGET_S REPS DUMP_FILE...

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>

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
static const char * kMode = "linked build flags (-O3, baseline x86-64; libpinocchio_default)";
#else
static const char * kMode = "header-only -march=native";
#endif

static double rel(const Eigen::MatrixXd & a, const Eigen::MatrixXd & b)
{
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

static void time_model(const std::string & name, pin::Model & model, const VectorXd & q,
                       const VectorXd & v, const VectorXd & a, double budget, int reps)
{
  for (const double gz : {-9.81})
  {
    model.gravity.setZero();
    model.gravity.linear()[2] = gz;
    pin::Data data(model);
    const VectorXd tau = pin::rnea(model, data, q, v, a);
    pin::computeABADerivatives(model, data, q, v, tau);
    const Eigen::MatrixXd dq = data.ddq_dq, dv = data.ddq_dv;
    Eigen::MatrixXd minv = data.Minv;
    minv.triangularView<Eigen::StrictlyLower>() = minv.transpose();
    const VectorXd ddq = data.ddq;
    pin::Data check(model);
    const VectorXd ddq_aba = pin::aba(model, check, q, v, tau);
    pin::crba(model, check, q);
    Eigen::MatrixXd M = check.M.triangularView<Eigen::Upper>();
    M.triangularView<Eigen::StrictlyLower>() = M.transpose();
    Eigen::MatrixXd fd_q(model.nv, model.nv), fd_v(model.nv, model.nv);
    const double h = 1e-6;
    for (int c = 0; c < model.nv; ++c)
    {
      VectorXd e = VectorXd::Zero(model.nv), qp(model.nq), qm(model.nq);
      e[c] = h;
      pin::integrate(model, q, e, qp);
      pin::integrate(model, q, -e, qm);
      // aba returns a reference to check.ddq: each result is copied out.
      const VectorXd aqp = pin::aba(model, check, qp, v, tau);
      const VectorXd aqm = pin::aba(model, check, qm, v, tau);
      const VectorXd avp = pin::aba(model, check, q, VectorXd(v + e), tau);
      const VectorXd avm = pin::aba(model, check, q, VectorXd(v - e), tau);
      fd_q.col(c) = (aqp - aqm) / (2 * h);
      fd_v.col(c) = (avp - avm) / (2 * h);
    }
    // The exact quantities to 1e-6 (M⁻¹ M − 1 grows with M's condition
    // number: 3e-8 on the 64-link chain), the differences (truncation
    // O(h²), round-off O(ε/h)) to 1e-3: a wrong derivative is off by O(1).
    const double err = std::max({rel(ddq, ddq_aba), rel(minv * M, Eigen::MatrixXd::Identity(model.nv, model.nv)),
                                 1e-3 * rel(dq, fd_q), 1e-3 * rel(dv, fd_v)});
    if (!(err < 1e-6))
    {
      std::printf("%s: CONSISTENCY CHECK FAILED (%.3g: ddq %.3g, Minv %.3g, dq %.3g, dv %.3g)\n",
                  name.c_str(), err, rel(ddq, ddq_aba),
                  rel(minv * M, Eigen::MatrixXd::Identity(model.nv, model.nv)), rel(dq, fd_q),
                  rel(dv, fd_v));
      std::exit(1);
    }
    const Stats s = time_it(
      [&] {
        do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(tau.data());
        pin::computeABADerivatives(model, data, q, v, tau);
        g_sink = data.ddq_dq(0, 0) + data.ddq_dv(0, 0) + data.Minv(0, 0);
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
  std::printf("Pinocchio %s computeABADerivatives, %s; %d repetitions of ~%.2f s; ns per call\n",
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
