// Pinocchio timing of one forward-dynamics evaluation of the vendored URDF
// robots (tests/data/urdf), to set beside `cargo bench --bench robots`.
//
// The models come from Pinocchio's own URDF parser through urdf_dump.py,
// which writes each pinocchio::Model's joints, placements and inertias with a
// state and Pinocchio's ABA result there; this program rebuilds the model
// with addJoint / appendBodyToJoint, checks ABA against the dumped result,
// then times, with zero joint torque and zero gravity:
//   (a)  aba(q, v, 0)
//   (b)  crba + nonLinearEffects + Pinocchio's tree-sparse Cholesky
//        (cholesky::decompose / solve, Featherstone's LTDL)
//   (b') crba + nonLinearEffects + a dense Eigen LLT of M (storage reused)
// The comparison figure is the best of the three.  See README.md for the
// build (build_urdf.sh) and the two modes (linked library / header-only).

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "timing_common.hpp"

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
static const char * kMode = "linked libpinocchio_default (explicit instantiations)";
using ArgVec = Eigen::Ref<const VectorXd>;
#else
static const char * kMode = "header-only (all algorithms compiled in this TU)";
using ArgVec = const VectorXd &;
#endif

static inline const VectorXd & eval_aba(
  const pin::Model & model, pin::Data & data, ArgVec q, ArgVec v, ArgVec tau)
{
  return pin::aba(model, data, q, v, tau, pin::Convention::LOCAL);
}

// M a = -nle by Pinocchio's tree-sparse LTDL.
static inline void eval_crba_sparse(
  const pin::Model & model, pin::Data & data, ArgVec q, ArgVec v, VectorXd & a)
{
  pin::crba(model, data, q, pin::Convention::LOCAL);
  a = -pin::nonLinearEffects(model, data, q, v);
  pin::cholesky::decompose(model, data);
  pin::cholesky::solve(model, data, a);
}

// M a = -nle by a dense LLT (upper triangle of data.M, storage reused).
static inline void eval_crba_dense(
  const pin::Model & model, pin::Data & data, ArgVec q, ArgVec v,
  Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> & llt, VectorXd & a)
{
  pin::crba(model, data, q, pin::Convention::LOCAL);
  a = -pin::nonLinearEffects(model, data, q, v);
  llt.compute(data.M);
  llt.solveInPlace(a);
}

// A fixed number of calls per repetition (the shared time_it sizes them by
// a time budget instead).
template<class F>
static Stats time_calls(F && f, long iters, int reps)
{
  for (long i = 0; i < iters / 10; ++i) f();
  std::vector<double> ns;
  for (int r = 0; r < reps; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < iters; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(iters));
  }
  std::sort(ns.begin(), ns.end());
  return {ns.front(), ns[ns.size() / 2]};
}

int main(int argc, char ** argv)
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s CALLS REPS DUMP_FILE...\n", argv[0]);
    return 2;
  }
  const long iters = std::atol(argv[1]);
  const int reps = std::atoi(argv[2]);
  std::printf("Pinocchio %s, mode: %s; %ld calls x %d repetitions; ns per call\n",
              PINOCCHIO_VERSION, kMode, iters, reps);
  std::printf("%-28s %4s %4s | %9s %9s | %9s %9s | %9s %9s | %9s\n", "model", "nq", "nv",
              "aba min", "median", "sparse min", "median", "dense min", "median", "best med");
  for (int k = 3; k < argc; ++k)
  {
    Dump d = load(argv[k]);
    pin::Data data(d.model);
    const VectorXd tau = VectorXd::Zero(d.model.nv);
    VectorXd a(d.model.nv), a2(d.model.nv);
    Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> llt(d.model.nv);
    const VectorXd ddq = eval_aba(d.model, data, d.q, d.v, tau);
    eval_crba_sparse(d.model, data, d.q, d.v, a);
    eval_crba_dense(d.model, data, d.q, d.v, llt, a2);
    const double scale = d.a.lpNorm<Eigen::Infinity>();
    const double e1 = (ddq - d.a).lpNorm<Eigen::Infinity>() / scale;
    const double e2 = (a - d.a).lpNorm<Eigen::Infinity>() / scale;
    const double e3 = (a2 - d.a).lpNorm<Eigen::Infinity>() / scale;
    if (e1 > 1e-9 || e2 > 1e-9 || e3 > 1e-9)
    {
      std::printf("%s: CONSISTENCY CHECK FAILED (%.3g %.3g %.3g)\n", argv[k], e1, e2, e3);
      return 1;
    }
    const Stats sa = time_calls(
      [&] {
        do_not_optimize(d.q.data()); do_not_optimize(d.v.data());
        g_sink = eval_aba(d.model, data, d.q, d.v, tau)[0];
        clobber();
      }, iters, reps);
    const Stats sb = time_calls(
      [&] {
        do_not_optimize(d.q.data()); do_not_optimize(d.v.data());
        eval_crba_sparse(d.model, data, d.q, d.v, a);
        g_sink = a[0];
        clobber();
      }, iters, reps);
    const Stats sc = time_calls(
      [&] {
        do_not_optimize(d.q.data()); do_not_optimize(d.v.data());
        eval_crba_dense(d.model, data, d.q, d.v, llt, a2);
        g_sink = a2[0];
        clobber();
      }, iters, reps);
    std::string name(argv[k]);
    name = name.substr(name.find_last_of('/') + 1);
    std::printf("%-28s %4d %4d | %9.1f %9.1f | %9.1f %9.1f | %9.1f %9.1f | %9.1f\n", name.c_str(),
                d.model.nq, d.model.nv, sa.min_ns, sa.median_ns, sb.min_ns, sb.median_ns,
                sc.min_ns, sc.median_ns, std::min({sa.median_ns, sb.median_ns, sc.median_ns}));
    std::fflush(stdout);
  }
  return 0;
}
