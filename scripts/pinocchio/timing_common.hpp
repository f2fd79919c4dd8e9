// Shared by the Pinocchio timing programs of this directory (rnea_timing.cpp,
// aba_derivatives_timing.cpp, urdf_robots_timing.cpp, chains_aba.cpp): the
// optimization barriers, the reader of the URDF model dumps of urdf_dump.py,
// the builder of the chains of kane::models::floating_tree, and the timing
// loop.
// Include it after the Pinocchio and standard headers.
#pragma once

namespace pin = pinocchio;
using Eigen::VectorXd;

template<class T>
inline void do_not_optimize(T const & value)
{
  asm volatile("" : : "r,m"(value) : "memory");
}
inline void clobber() { asm volatile("" : : : "memory"); }
static volatile double g_sink = 0.0;


struct Dump
{
  pin::Model model;
  VectorXd q, v, a;
};

static Eigen::Vector3d read3(std::istream & in)
{
  Eigen::Vector3d x;
  in >> x[0] >> x[1] >> x[2];
  return x;
}

static pin::JointModel make_joint(const std::string & type, std::istream & in)
{
  if (type == "JointModelFreeFlyer") return pin::JointModelFreeFlyer();
  if (type == "JointModelRX") return pin::JointModelRX();
  if (type == "JointModelRY") return pin::JointModelRY();
  if (type == "JointModelRZ") return pin::JointModelRZ();
  if (type == "JointModelPX") return pin::JointModelPX();
  if (type == "JointModelPY") return pin::JointModelPY();
  if (type == "JointModelPZ") return pin::JointModelPZ();
  if (type == "JointModelRUBX") return pin::JointModelRUBX();
  if (type == "JointModelRUBY") return pin::JointModelRUBY();
  if (type == "JointModelRUBZ") return pin::JointModelRUBZ();
  if (type == "JointModelRevoluteUnaligned") return pin::JointModelRevoluteUnaligned(read3(in));
  if (type == "JointModelPrismaticUnaligned") return pin::JointModelPrismaticUnaligned(read3(in));
  if (type == "JointModelRevoluteUnboundedUnaligned")
    return pin::JointModelRevoluteUnboundedUnaligned(read3(in));
  throw std::runtime_error("unsupported joint type " + type);
}

static Dump load(const std::string & path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  int nq, nv, nj;
  in >> nq >> nv >> nj;
  Dump d;
  for (int i = 0; i < nj; ++i)
  {
    std::string name, type;
    int parent;
    in >> name >> parent >> type;
    const pin::JointModel jm = make_joint(type, in);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) in >> R(r, c);
    const Eigen::Vector3d p = read3(in);
    double m;
    in >> m;
    const Eigen::Vector3d lever = read3(in);
    double xx, xy, yy, xz, yz, zz;
    in >> xx >> xy >> yy >> xz >> yz >> zz;
    Eigen::Matrix3d I;
    I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    const pin::JointIndex id = d.model.addJoint(pin::JointIndex(parent), jm, pin::SE3(R, p), name);
    d.model.appendBodyToJoint(id, pin::Inertia(m, lever, I), pin::SE3::Identity());
  }
  d.model.gravity.setZero();
  if (d.model.nq != nq || d.model.nv != nv) throw std::runtime_error("nq/nv mismatch in " + path);
  d.q.resize(nq);
  d.v.resize(nv);
  d.a.resize(nv);
  for (int i = 0; i < nq; ++i) in >> d.q[i];
  for (int i = 0; i < nv; ++i) in >> d.v[i];
  for (int i = 0; i < nv; ++i) in >> d.a[i];
  if (!in) throw std::runtime_error("truncated " + path);
  return d;
}

static pin::Model build_model(int limbs, int links)
{
  pin::Model model;
  const double mb = 5.0, side = 0.4;
  const pin::JointIndex base =
    model.addJoint(0, pin::JointModelFreeFlyer(), pin::SE3::Identity(), "base");
  const double ib = mb * (side * side + side * side) / 12.0;
  model.appendBodyToJoint(
    base, pin::Inertia(mb, Eigen::Vector3d::Zero(), Eigen::Vector3d(ib, ib, ib).asDiagonal()),
    pin::SE3::Identity());
  const double m = 1.0, r = 0.02, len = 0.3;
  const double axial = m * r * r / 2.0, transverse = m * (3.0 * r * r + len * len) / 12.0;
  const pin::Inertia link(m, Eigen::Vector3d(len / 2.0, 0.0, 0.0),
                          Eigen::Vector3d(axial, transverse, transverse).asDiagonal());
  for (int l = 0; l < limbs; ++l)
  {
    pin::JointIndex parent = base;
    for (int i = 0; i < links; ++i)
    {
      pin::SE3 placement = pin::SE3::Identity();
      if (i == 0)
      {
        const Eigen::Matrix3d rz =
          Eigen::AngleAxisd(l * M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        placement.rotation() = rz;
        placement.translation() = rz * Eigen::Vector3d(side / 2.0, 0.0, 0.0);
      }
      else
        placement.translation() << len, 0.0, 0.0;
      const std::string name = "j" + std::to_string(l) + "_" + std::to_string(i);
      pin::JointIndex j;
      switch (i % 3)
      {
      case 0: j = model.addJoint(parent, pin::JointModelRZ(), placement, name); break;
      case 1: j = model.addJoint(parent, pin::JointModelRY(), placement, name); break;
      default: j = model.addJoint(parent, pin::JointModelRX(), placement, name); break;
      }
      model.appendBodyToJoint(j, link, pin::SE3::Identity());
      parent = j;
    }
  }
  model.gravity.setZero();
  return model;
}

struct Stats
{
  double min_ns, median_ns;
  long iters = 0;  // calls per repetition (time_it)
};

// Calls per repetition chosen so that one repetition takes about `budget_s`.
template<class F>
static Stats time_it(F && f, double budget_s, int reps)
{
  auto run = [&](long n) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / double(n);
  };
  const double est = run(200);
  const long iters = std::max(200L, long(budget_s * 1e9 / est));
  run(iters / 10);  // warm-up
  std::vector<double> ns;
  for (int k = 0; k < reps; ++k) ns.push_back(run(iters));
  std::sort(ns.begin(), ns.end());
  return Stats{ns.front(), ns[ns.size() / 2], iters};
}
