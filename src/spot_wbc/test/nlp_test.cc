// The solver-independent NLP blocks and the Ipopt adapter on a closed-form problem.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "spot_wbc/ipopt_solver.h"
#include "spot_wbc/nlp/element_constraint_set.h"
#include "spot_wbc/nlp/problem.h"

namespace spot_wbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// x0 * x1 * x2 + sin(x3) x0 = c (one element, nonlinear in all) and x0 + x1 >= 1 (linear).
class ToyConstraint final : public nlp::ElementConstraintSet<ToyConstraint> {
 public:
  ToyConstraint(const nlp::VariableSet& x, double c) : ElementConstraintSet("toy") {
    nlp::Element a;
    a.vars = {x.index(0), x.index(1), x.index(2), x.index(3)};
    a.nonlinear = {0, 1, 2, 3};
    a.kind = 0;
    AddElement(a, {c}, {c});
    nlp::Element b;
    b.vars = {x.index(0), x.index(1)};
    b.kind = 1;
    AddElement(b, {1.0}, {kInf});
  }
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const {
    using std::sin;
    if (e.kind == 0) {
      g[0] = x[0] * x[1] * x[2] + sin(x[3]) * x[0];
    } else {
      g[0] = x[0] + x[1];
    }
  }
};

struct Toy {
  nlp::Problem p;
  std::shared_ptr<nlp::VariableSet> x = std::make_shared<nlp::VariableSet>("x", 4);
  std::shared_ptr<ToyConstraint> c;
  Toy() {
    for (int i = 0; i < 4; ++i) x->SetBounds(i, -3.0, 3.0);
    p.AddVariableSet(x);
    c = std::make_shared<ToyConstraint>(*x, 2.0);
    p.AddConstraintSet(c);
    auto cost = std::make_shared<nlp::QuadraticCost>("q");
    for (int i = 0; i < 4; ++i) cost->AddTerm(i, 1.0 + i, 0.5 * i);
    p.AddCost(cost);
  }
};

TEST(Nlp, ProblemStacksSetsAndBounds) {
  Toy t;
  EXPECT_EQ(t.p.NumVariables(), 4);
  EXPECT_EQ(t.p.NumConstraints(), 2);
  EXPECT_EQ(t.x->offset(), 0);
  EXPECT_THROW(t.p.AddVariableSet(std::make_shared<nlp::VariableSet>("x", 1)), std::invalid_argument);
  EXPECT_THROW(t.x->SetBounds(0, 1.0, 0.0), std::invalid_argument);
  double lo[2], up[2];
  t.p.GetConstraintBounds(lo, up);
  EXPECT_EQ(lo[0], 2.0);
  EXPECT_EQ(up[1], kInf);
}

TEST(Nlp, ElementJacobianAndHessianMatchClosedForm) {
  Toy t;
  const double x[4] = {0.3, -1.2, 0.7, 0.4};
  std::vector<double> jv(static_cast<std::size_t>(t.p.JacobianNonZeros()));
  t.p.JacobianValues(x, jv.data());
  // Row 0: d/dx of x0 x1 x2 + sin(x3) x0.
  EXPECT_NEAR(jv[0], x[1] * x[2] + std::sin(x[3]), 1e-14);
  EXPECT_NEAR(jv[1], x[0] * x[2], 1e-14);
  EXPECT_NEAR(jv[2], x[0] * x[1], 1e-14);
  EXPECT_NEAR(jv[3], std::cos(x[3]) * x[0], 1e-14);
  EXPECT_EQ(jv[4], 1.0);
  EXPECT_EQ(jv[5], 1.0);
  const int nh = t.p.HessianNonZeros();
  std::vector<int> hr(static_cast<std::size_t>(nh)), hc(static_cast<std::size_t>(nh));
  std::vector<double> hv(static_cast<std::size_t>(nh));
  t.p.HessianStructure(hr.data(), hc.data());
  const double lambda[2] = {1.5, -7.0};
  t.p.HessianValues(x, 2.0, lambda, hv.data());
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  for (int k = 0; k < nh; ++k) {
    ASSERT_GE(hr[static_cast<std::size_t>(k)], hc[static_cast<std::size_t>(k)]);
    H(hr[static_cast<std::size_t>(k)], hc[static_cast<std::size_t>(k)]) += hv[static_cast<std::size_t>(k)];
  }
  Eigen::Matrix4d ref = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 4; ++i) ref(i, i) = 2.0 * 2.0 * (1.0 + i);  // sigma * cost
  ref(1, 0) += 1.5 * x[2];
  ref(2, 0) += 1.5 * x[1];
  ref(2, 1) += 1.5 * x[0];
  ref(3, 0) += 1.5 * std::cos(x[3]);
  ref(3, 3) += 1.5 * (-std::sin(x[3]) * x[0]);
  EXPECT_LT((H - ref).cwiseAbs().maxCoeff(), 1e-13) << H << "\n\n" << ref;
}

TEST(Nlp, IpoptSolvesToyAndReportsViolations) {
  for (bool exact : {true, false}) {
    Toy t;
    t.x->mutable_values() << 1.0, 1.0, 1.0, 0.0;
    IpoptOptions o;
    o.exact_hessian = exact;
    const SolveResult r = SolveWithIpopt(t.p, o);
    ASSERT_TRUE(r.is_success()) << r.ipopt_message;
    EXPECT_LT(r.constraint_violation, 1e-7);
    Eigen::VectorXd g(2);
    t.p.EvaluateConstraints(r.x.data(), g.data());
    EXPECT_NEAR(g(0), 2.0, 1e-7);
    EXPECT_GE(g(1), 1.0 - 1e-7);
    EXPECT_GT(r.iterations, 0);
  }
  // An infeasible version: x0 + x1 >= 1 with both bounded in [-3, 0].
  Toy t;
  t.x->SetBounds(0, -3.0, 0.0);
  t.x->SetBounds(1, -3.0, 0.0);
  const SolveResult r = SolveWithIpopt(t.p, IpoptOptions{});
  EXPECT_FALSE(r.is_success());
  bool found = false;
  for (const auto& v : t.p.Violations(r.x)) found |= (v.group == "toy" && v.violation > 0.5);
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace spot_wbc
