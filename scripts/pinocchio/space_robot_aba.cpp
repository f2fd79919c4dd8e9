// Pinocchio timing of one forward-dynamics evaluation of the 3-body
// free-floating space robot (satellite + two prescribed revolute arms).
//
// See README.md beside this file for how to build and run it.
//
// Two build modes:
//   * LINKED  (-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, link libpinocchio_default):
//     aba / crba / rnea are called with Eigen::Ref<const VectorXd> arguments so that
//     the explicitly instantiated code inside the wheel's shared library runs
//     (that code was compiled by the wheel's build, SSE2 only).
//   * HEADER-ONLY (no define, no library): every algorithm is instantiated in this
//     translation unit and compiled with this command line's flags
//     (e.g. -O3 -march=native).
//
// Variants timed:
//   (a)  aba(model, data, q, v, tau)                     -- full 8-DOF forward dynamics
//   (a') the same with Convention::WORLD (timed for information only: at orbit-scale
//        positions WORLD loses ~7 digits, see the check printed at start-up)
//   (b)  crba + rnea(q, v, [0_6, qdd_arm]) + LLT of the 6x6 base block
//        -> base accelerations with the arm accelerations prescribed
//   (b') the same with crba(..., Convention::WORLD)

#include <pinocchio/multibody.hpp>  // Pinocchio 4 layout: Model, Data, joints
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace pin = pinocchio;
using Eigen::VectorXd;

template<class T>
inline void do_not_optimize(T const & value)
{
  asm volatile("" : : "r,m"(value) : "memory");
}
inline void clobber() { asm volatile("" : : : "memory"); }

static volatile double g_sink = 0.0;

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
static const char * kMode = "linked libpinocchio_default (explicit instantiations)";
using ArgVec = Eigen::Ref<const VectorXd>;
#else
static const char * kMode = "header-only (all algorithms compiled in this TU)";
using ArgVec = const VectorXd &;
#endif

static pin::Model build_model()
{
  pin::Model model;
  model.name = "space_robot";

  // Satellite: 5 kg box 1 x 0.2 x 0.2 m, com at origin.
  const double M = 5.0;
  const pin::JointIndex base = model.addJoint(
    0, pin::JointModelFreeFlyer(), pin::SE3::Identity(), "base");
  model.appendBodyToJoint(
    base,
    pin::Inertia(M, Eigen::Vector3d::Zero(),
                 Eigen::Vector3d(M / 150.0, 13.0 * M / 150.0, 13.0 * M / 150.0).asDiagonal()),
    pin::SE3::Identity());

  // Arms: slender rods, mass M/4, length 1, transverse inertia m/12 about com.
  const double m = M / 4.0;
  const Eigen::Matrix3d Irod = Eigen::Vector3d(0.0, m / 12.0, m / 12.0).asDiagonal();

  // Yellow arm: revolute about Y at (0.5, 0, 0), com at (-0.5, 0, 0) in the arm frame.
  pin::SE3 Py = pin::SE3::Identity();
  Py.translation() << 0.5, 0.0, 0.0;
  const pin::JointIndex jy = model.addJoint(base, pin::JointModelRY(), Py, "yellow");
  model.appendBodyToJoint(
    jy, pin::Inertia(m, Eigen::Vector3d(-0.5, 0.0, 0.0), Irod), pin::SE3::Identity());

  // Green arm: revolute about Z at (-0.5, 0.1, 0), com at (0.5, 0, 0) in the arm frame.
  pin::SE3 Pz = pin::SE3::Identity();
  Pz.translation() << -0.5, 0.1, 0.0;
  const pin::JointIndex jz = model.addJoint(base, pin::JointModelRZ(), Pz, "green");
  model.appendBodyToJoint(
    jz, pin::Inertia(m, Eigen::Vector3d(0.5, 0.0, 0.0), Irod), pin::SE3::Identity());

  // Free floating, no external force: Pinocchio's default gravity (-9.81 z) must go.
  model.gravity.setZero();
  return model;
}

// ----- the two du/dt formulations --------------------------------------------------------
static inline const VectorXd & eval_aba(
  const pin::Model & model, pin::Data & data, ArgVec q, ArgVec v, ArgVec tau,
  pin::Convention conv)
{
  return pin::aba(model, data, q, v, tau, conv);
}

// Base accelerations (6) given prescribed arm accelerations a0 = [0_6, qdd_arm]:
//   M_bb a_b = -(rnea(q, v, a0))_b      (no external force / no base actuation)
static inline void eval_crba_rnea_llt(
  const pin::Model & model, pin::Data & data, ArgVec q, ArgVec v, ArgVec a0,
  pin::Convention conv, Eigen::Matrix<double, 6, 1> & ab)
{
  pin::crba(model, data, q, conv);  // upper triangle of data.M
  const VectorXd & b = pin::rnea(model, data, q, v, a0);
  Eigen::Matrix<double, 6, 6> Mbb = data.M.topLeftCorner<6, 6>();
  Eigen::LLT<Eigen::Matrix<double, 6, 6>, Eigen::Upper> llt(Mbb);
  ab = -b.head<6>();
  llt.solveInPlace(ab);
}

// ----- timing harness --------------------------------------------------------------------
struct Stats
{
  double min_ns, median_ns;
  std::vector<double> all;
};

template<class F>
static Stats time_it(F && f, long iters, int reps)
{
  for (long i = 0; i < iters / 10; ++i) f();  // warm-up
  std::vector<double> ns;
  for (int r = 0; r < reps; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < iters; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(iters));
  }
  Stats s;
  s.all = ns;
  std::sort(ns.begin(), ns.end());
  s.min_ns = ns.front();
  s.median_ns = ns[ns.size() / 2];
  return s;
}

static void report(const char * name, const Stats & s)
{
  std::printf("%-44s min %8.1f ns   median %8.1f ns   [", name, s.min_ns, s.median_ns);
  for (double x : s.all) std::printf(" %.1f", x);
  std::printf(" ]\n");
  std::fflush(stdout);
}

int main(int argc, char ** argv)
{
  const long iters = argc > 1 ? std::atol(argv[1]) : 2000000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 7;

  const pin::Model model = build_model();
  pin::Data data(model);
  std::printf("Pinocchio %s, mode: %s\n", PINOCCHIO_VERSION, kMode);
  std::printf("model: nq=%d nv=%d njoints=%d, total mass %.3f\n", model.nq, model.nv,
              model.njoints, [&] { double s = 0; for (auto & I : model.inertias) s += I.mass(); return s; }());

  // State. q = [p (3), quat x y z w (4), theta_y, theta_z]
  VectorXd q(model.nq);
  q << 5681e3, 3161e3, 4437e3, 0.25164558446320373, -0.6322326369449692,
    -0.21978164181107326, 0.699036781954006, 0.3, -0.1;
  // v = [linear (local frame), angular (local frame), theta_y', theta_z']
  VectorXd v(model.nv);
  v << 2.0, 4.0, 1.0, 0.45, 0.03, -0.02, 0.5, -0.05;
  // Prescribed arm accelerations (any values; the problem's are sinusoids).
  const double qdd_y = -0.2, qdd_z = 0.03;
  VectorXd a0 = VectorXd::Zero(model.nv);
  a0[6] = qdd_y;
  a0[7] = qdd_z;

  // ----- correctness: (b) vs (a) ----------------------------------------------------
  Eigen::Matrix<double, 6, 1> ab;
  eval_crba_rnea_llt(model, data, q, v, a0, pin::Convention::LOCAL, ab);
  VectorXd afull = a0;
  afull.head<6>() = ab;
  VectorXd tau = pin::rnea(model, data, q, v, afull);  // base rows should be ~0
  const double base_resid = tau.head<6>().norm();
  tau.head<6>().setZero();                               // tau = [0_6, arm torques]
  VectorXd ddq = eval_aba(model, data, q, v, tau, pin::Convention::LOCAL);
  VectorXd ddq_w = eval_aba(model, data, q, v, tau, pin::Convention::WORLD);
  Eigen::Matrix<double, 6, 1> ab_w;
  eval_crba_rnea_llt(model, data, q, v, a0, pin::Convention::WORLD, ab_w);
  std::printf("base accel (b): [%.12g %.12g %.12g %.12g %.12g %.12g]\n", ab[0], ab[1], ab[2],
              ab[3], ab[4], ab[5]);
  std::printf("arm torques tau: [%.12g %.12g], |rnea base rows| = %.3g\n", tau[6], tau[7],
              base_resid);
  std::printf("check |aba(tau) - [ab, qdd_arm]| LOCAL = %.3g, WORLD = %.3g, |b WORLD - b LOCAL| = %.3g\n",
              (ddq - afull).norm(), (ddq_w - afull).norm(), (ab_w - ab).norm());
  // WORLD convention expresses spatial quantities at the world origin; with the base
  // ~7.9e6 m away it loses ~7 digits to cancellation.  Re-check WORLD at p = 0.
  {
    VectorXd q0 = q;
    q0.head<3>().setZero();
    Eigen::Matrix<double, 6, 1> abl, abw;
    eval_crba_rnea_llt(model, data, q0, v, a0, pin::Convention::LOCAL, abl);
    eval_crba_rnea_llt(model, data, q0, v, a0, pin::Convention::WORLD, abw);
    VectorXd dl = eval_aba(model, data, q0, v, tau, pin::Convention::LOCAL);
    VectorXd dw = eval_aba(model, data, q0, v, tau, pin::Convention::WORLD);
    std::printf("at p = 0: |aba WORLD - aba LOCAL| = %.3g, |b WORLD - b LOCAL| = %.3g\n",
                (dw - dl).norm(), (abw - abl).norm());
    if ((dw - dl).norm() > 1e-9 || (abw - abl).norm() > 1e-9 || (abl - ab).norm() > 1e-9)
    {
      std::printf("CONSISTENCY CHECK FAILED (p = 0)\n");
      return 1;
    }
  }
  if ((ddq - afull).norm() > 1e-9)
  {
    std::printf("CONSISTENCY CHECK FAILED\n");
    return 1;
  }

  std::printf("iterations per repetition: %ld, repetitions: %d\n", iters, reps);

  report("(a)  aba LOCAL (8-DOF forward dynamics)", time_it(
    [&] {
      do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(tau.data());
      const VectorXd & r = eval_aba(model, data, q, v, tau, pin::Convention::LOCAL);
      g_sink = r[3];
      clobber();
    }, iters, reps));

  report("(a') aba WORLD", time_it(
    [&] {
      do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(tau.data());
      const VectorXd & r = eval_aba(model, data, q, v, tau, pin::Convention::WORLD);
      g_sink = r[3];
      clobber();
    }, iters, reps));

  report("(b)  crba LOCAL + rnea + 6x6 LLT solve", time_it(
    [&] {
      do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(a0.data());
      Eigen::Matrix<double, 6, 1> x;
      eval_crba_rnea_llt(model, data, q, v, a0, pin::Convention::LOCAL, x);
      g_sink = x[3];
      clobber();
    }, iters, reps));

  report("(b') crba WORLD + rnea + 6x6 LLT solve", time_it(
    [&] {
      do_not_optimize(q.data()); do_not_optimize(v.data()); do_not_optimize(a0.data());
      Eigen::Matrix<double, 6, 1> x;
      eval_crba_rnea_llt(model, data, q, v, a0, pin::Convention::WORLD, x);
      g_sink = x[3];
      clobber();
    }, iters, reps));

  // Empty-loop baseline (harness overhead per iteration).
  report("baseline: empty loop body", time_it(
    [&] {
      do_not_optimize(q.data());
      g_sink = q[3];
      clobber();
    }, iters, reps));
  return 0;
}
