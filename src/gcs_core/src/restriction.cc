#include "restriction.h"

#include "deadline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace gcs::internal {
namespace {

struct PathProgram {
  LinearProgram lp;               // variables: x of each path vertex, stacked
  std::vector<int> offset;        // first column of each path vertex
  double constant = 0.0;          // constant costs
  bool has_norm_costs = false;
  bool has_nonconvex = false;
};

PathProgram BuildPathProgram(const GraphOfConvexSets& g, const std::vector<EdgeId>& edges,
                             const std::vector<VertexId>& verts) {
  PathProgram pp;
  LinearProgram& lp = pp.lp;
  for (VertexId v : verts) {
    pp.offset.push_back(lp.num_cols());
    for (int j = 0; j < g.vertex(v).set.dim(); ++j) lp.AddVariable(-kInf, kInf);
  }
  auto add_set = [&](const Polytope& set, auto col) {
    for (int i = 0; i < set.num_inequalities(); ++i) {
      const int row = lp.AddRow(-kInf, set.b()(i));
      for (int j = 0; j < set.dim(); ++j) lp.Add(row, col(j), set.A()(i, j));
    }
    for (int i = 0; i < set.num_equalities(); ++i) {
      const int row = lp.AddRow(set.d()(i), set.d()(i));
      for (int j = 0; j < set.dim(); ++j) lp.Add(row, col(j), set.C()(i, j));
    }
  };
  for (size_t i = 0; i < verts.size(); ++i) {
    const int off = pp.offset[i];
    add_set(g.vertex(verts[i]).set, [off](int j) { return off + j; });
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& ed = g.edge(edges[i]);
    const int nu = g.vertex(ed.u).set.dim();
    const int ou = pp.offset[i], ov = pp.offset[i + 1];
    auto col = [nu, ou, ov](int j) { return j < nu ? ou + j : ov + j - nu; };
    for (const auto& c : ed.constraints) add_set(c, col);
    for (const auto& c : ed.costs) {
      if (c.kind == EdgeCost::Kind::kConstant) {
        pp.constant += c.c;
      } else if (c.kind == EdgeCost::Kind::kLinear) {
        pp.constant += c.c;
        for (int j = 0; j < c.a.size(); ++j) lp.obj[col(j)] += c.a(j);
      } else {
        pp.has_norm_costs = true;
      }
    }
    if (!ed.nonconvex.empty()) pp.has_nonconvex = true;
  }
  return pp;
}

Eigen::VectorXd EdgeZ(const GraphOfConvexSets& g, const PathProgram& pp, size_t i, EdgeId e,
                      const double* x) {
  const Edge& ed = g.edge(e);
  const int nu = g.vertex(ed.u).set.dim(), nv = g.vertex(ed.v).set.dim();
  Eigen::VectorXd z(nu + nv);
  for (int j = 0; j < nu; ++j) z(j) = x[pp.offset[i] + j];
  for (int j = 0; j < nv; ++j) z(nu + j) = x[pp.offset[i + 1] + j];
  return z;
}

// Column of entry j of z = [x_u; x_v] for the i-th edge of the path.
int EdgeCol(const GraphOfConvexSets& g, const PathProgram& pp, const std::vector<EdgeId>& edges,
            size_t i, int j) {
  const int nu = g.vertex(g.edge(edges[i]).u).set.dim();
  return j < nu ? pp.offset[i] + j : pp.offset[i + 1] + j - nu;
}

double PathCost(const GraphOfConvexSets& g, const PathProgram& pp,
                const std::vector<EdgeId>& edges, const double* x) {
  double cost = 0.0;
  for (size_t i = 0; i < edges.size(); ++i) cost += g.EdgeCostValue(edges[i], EdgeZ(g, pp, i, edges[i], x));
  return cost;
}

// ---------------------------------------------------------------- Ipopt adapter
// min  lin.x + sum_e norm costs_e(z_e)   s.t.  row_lo <= A x <= row_hi   (convex).
class PathNlp final : public Ipopt::TNLP {
 public:
  PathNlp(const GraphOfConvexSets& g, const PathProgram& pp, const std::vector<EdgeId>& edges,
          std::vector<double> x0, const Deadline& deadline)
      : g_(g), pp_(pp), edges_(edges), x0_(std::move(x0)), deadline_(deadline) {
    // Hessian: dense lower triangle of each edge block (duplicates are summed by Ipopt).
    for (size_t i = 0; i < edges.size(); ++i) {
      const int n = g.edge_dim(edges[i]);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) {
          const int ca = Col(i, a), cb = Col(i, b);
          hrow_.push_back(std::max(ca, cb));
          hcol_.push_back(std::min(ca, cb));
        }
    }
  }

  std::vector<double> solution;
  bool solved = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = pp_.lp.num_cols();
    m = pp_.lp.num_rows();
    nnz_jac = static_cast<int>(pp_.lp.t_val.size());
    nnz_h = static_cast<int>(hrow_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int j = 0; j < n; ++j) {
      xl[j] = std::isinf(pp_.lp.col_lo[j]) ? -1e19 : pp_.lp.col_lo[j];
      xu[j] = std::isinf(pp_.lp.col_hi[j]) ? 1e19 : pp_.lp.col_hi[j];
    }
    for (int i = 0; i < m; ++i) {
      gl[i] = std::isinf(pp_.lp.row_lo[i]) ? -1e19 : pp_.lp.row_lo[i];
      gu[i] = std::isinf(pp_.lp.row_hi[i]) ? 1e19 : pp_.lp.row_hi[i];
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = 0.0;
    for (int j = 0; j < n; ++j) f += pp_.lp.obj[j] * x[j];
    for (size_t i = 0; i < edges_.size(); ++i) {
      const Eigen::VectorXd z = EdgeZ(g_, pp_, i, edges_[i], x);
      for (const auto& c : g_.edge(edges_[i]).costs) {
        if (c.kind == EdgeCost::Kind::kSquaredNorm) f += (c.M * z + c.m).squaredNorm();
        if (c.kind == EdgeCost::Kind::kNorm) f += Smooth((c.M * z + c.m).squaredNorm());
      }
    }
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* gf) override {
    for (int j = 0; j < n; ++j) gf[j] = pp_.lp.obj[j];
    for (size_t i = 0; i < edges_.size(); ++i) {
      const Eigen::VectorXd z = EdgeZ(g_, pp_, i, edges_[i], x);
      Eigen::VectorXd grad = Eigen::VectorXd::Zero(z.size());
      for (const auto& c : g_.edge(edges_[i]).costs) {
        if (c.kind != EdgeCost::Kind::kSquaredNorm && c.kind != EdgeCost::Kind::kNorm) continue;
        const Eigen::VectorXd r = c.M * z + c.m;
        if (c.kind == EdgeCost::Kind::kSquaredNorm) grad += 2.0 * c.M.transpose() * r;
        if (c.kind == EdgeCost::Kind::kNorm) grad += c.M.transpose() * r / Smooth(r.squaredNorm());
      }
      for (int j = 0; j < z.size(); ++j) gf[Col(i, j)] += grad(j);
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* gv) override {
    std::fill(gv, gv + m, 0.0);
    for (size_t k = 0; k < pp_.lp.t_val.size(); ++k)
      gv[pp_.lp.t_row[k]] += pp_.lp.t_val[k] * x[pp_.lp.t_col[k]];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(pp_.lp.t_row.begin(), pp_.lp.t_row.end(), iRow);
      std::copy(pp_.lp.t_col.begin(), pp_.lp.t_col.end(), jCol);
    } else {
      std::copy(pp_.lp.t_val.begin(), pp_.lp.t_val.end(), values);
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(hrow_.begin(), hrow_.end(), iRow);
      std::copy(hcol_.begin(), hcol_.end(), jCol);
      return true;
    }
    size_t pos = 0;
    for (size_t i = 0; i < edges_.size(); ++i) {
      const Eigen::VectorXd z = EdgeZ(g_, pp_, i, edges_[i], x);
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(z.size(), z.size());
      for (const auto& c : g_.edge(edges_[i]).costs) {
        if (c.kind == EdgeCost::Kind::kSquaredNorm) H += sigma * 2.0 * c.M.transpose() * c.M;
        if (c.kind == EdgeCost::Kind::kNorm) {
          const Eigen::VectorXd r = c.M * z + c.m;
          const double f = Smooth(r.squaredNorm());
          const Eigen::MatrixXd inner =
              Eigen::MatrixXd::Identity(r.size(), r.size()) / f - r * r.transpose() / (f * f * f);
          H += sigma * c.M.transpose() * inner * c.M;
        }
      }
      for (int a = 0; a < H.rows(); ++a)
        for (int b = 0; b <= a; ++b) values[pos++] = H(a, b);
    }
    return true;
  }
  // Ipopt 3.11 has only a CPU-time limit (max_cpu_time): the wall-clock deadline is checked
  // here, after every iteration (a stop keeps the LP's point).
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !deadline_.expired();
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution.assign(x, x + n);
    solved = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  }

 private:
  static double Smooth(double sq) { return std::sqrt(sq + 1e-16); }
  int Col(size_t i, int j) const { return EdgeCol(g_, pp_, edges_, i, j); }

  const GraphOfConvexSets& g_;
  const PathProgram& pp_;
  const std::vector<EdgeId>& edges_;
  std::vector<double> x0_;
  Deadline deadline_;
  std::vector<int> hrow_, hcol_;
};

bool RunIpopt(PathNlp* nlp, const SolveOptions& options, double time_limit_s) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetNumericValue("tol", 1e-9);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetIntegerValue("max_iter", 500);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (std::isfinite(time_limit_s))
    app->Options()->SetNumericValue("max_cpu_time", std::max(time_limit_s, 0.01));
  if (app->Initialize() != Ipopt::Solve_Succeeded) return false;
  Ipopt::SmartPtr<Ipopt::TNLP> ptr(nlp);
  app->OptimizeTNLP(ptr);
  // The SmartPtr must not delete the caller's object: keep one extra reference alive.
  return nlp->solved;
}

}  // namespace

std::vector<VertexId> PathVertices(const GraphOfConvexSets& g, const std::vector<EdgeId>& edges) {
  if (edges.empty()) throw std::invalid_argument("SolveRestriction: the path has no edge");
  std::vector<VertexId> verts{g.edge(edges.front()).u};
  for (EdgeId e : edges) {
    const Edge& ed = g.edge(e);
    if (ed.u != verts.back())
      throw std::invalid_argument("SolveRestriction: edge " + ed.name +
                                  " does not start where the previous edge ends");
    verts.push_back(ed.v);
  }
  return verts;
}

RestrictionOutcome SolvePathRestriction(const GraphOfConvexSets& g,
                                        const std::vector<EdgeId>& edges,
                                        const SolveOptions& options, bool with_nonconvex,
                                        double time_limit_s) {
  const std::vector<VertexId> verts = PathVertices(g, edges);
  const PathProgram pp = BuildPathProgram(g, edges, verts);
  const Deadline deadline(time_limit_s);
  RestrictionOutcome out;
  // The convex program of a path: an LP, then Ipopt from its point when there are norm costs.
  auto convex_solve = [&](const PathProgram& prog, std::vector<double>* x) {
    const LpSolution lp = SolveLp(prog.lp, deadline.remaining(), false);
    if (lp.status == LpStatus::kInfeasible) return RestrictionOutcome::Status::kInfeasible;
    if (lp.status != LpStatus::kOptimal) return RestrictionOutcome::Status::kFailed;
    *x = lp.x;
    if (prog.has_norm_costs) {
      Ipopt::SmartPtr<PathNlp> nlp = new PathNlp(g, prog, edges, *x, deadline);
      // Ipopt's point replaces the LP's if it is better; feasibility is verified below.
      if (!deadline.expired() && RunIpopt(Ipopt::GetRawPtr(nlp), options, deadline.remaining()) &&
          PathCost(g, prog, edges, nlp->solution.data()) <= PathCost(g, prog, edges, x->data()) + 1e-12)
        *x = nlp->solution;
    }
    return RestrictionOutcome::Status::kSolved;
  };
  std::vector<double> x;
  auto status = RestrictionOutcome::Status::kFailed;
  bool all_constant = !pp.has_norm_costs;
  for (double c : pp.lp.obj) all_constant = all_constant && c == 0.0;
  if (options.centering > 0.0 && all_constant) {
    // Every feasible point has the same cost: take the one deepest inside the vertex sets. Each
    // path vertex i gets a margin m_i in [0, centering] that every inequality of its set must
    // keep (a.x + m_i ||a|| <= b), and the LP maximizes sum m_i.
    PathProgram centred = pp;
    LinearProgram& lp = centred.lp;
    int row = 0;
    for (size_t i = 0; i < verts.size(); ++i) {
      const Polytope& set = g.vertex(verts[i]).set;
      const int m = lp.AddVariable(0.0, options.centering, -1.0);
      // The set's inequality rows were added first, vertex by vertex, then its equalities.
      for (int k = 0; k < set.num_inequalities(); ++k) lp.Add(row + k, m, set.A().row(k).norm());
      row += set.num_inequalities() + set.num_equalities();
    }
    std::vector<double> xc;
    if (convex_solve(centred, &xc) == RestrictionOutcome::Status::kSolved) {
      xc.resize(pp.lp.num_cols());
      x = std::move(xc);
      status = RestrictionOutcome::Status::kSolved;
    }
  }
  if (status != RestrictionOutcome::Status::kSolved) status = convex_solve(pp, &x);
  if (status != RestrictionOutcome::Status::kSolved) {
    out.status = status;
    return out;
  }
  const std::vector<double> convex_x = x;
  // Non-convex constraints ||M z + m|| >= r by the penalty convex-concave procedure (Lipp & Boyd):
  // replace each by its linearization g.(M z + m) + s >= r, g the unit direction at the current
  // point (an inner approximation, since ||v|| >= g.v), with a slack s >= 0 of growing price tau;
  // solve the convex program and repeat. A solution with zero slacks meets the true constraints.
  const bool nonconvex = with_nonconvex && pp.has_nonconvex;
  if (nonconvex) {
    bool ok = false;
    double previous = kInf, tau = 1.0;
    std::vector<double> xk = x;
    // Each round is a convex solve: none is started past the deadline (then the constraints
    // count as not met unless an earlier round met them).
    for (int iter = 0; iter < 60 && !deadline.expired(); ++iter, tau = std::min(2.0 * tau, 1e6)) {
      PathProgram cur = pp;
      xk.resize(pp.lp.num_cols());
      // Values v = M z + m of every non-convex constraint along the path, in order.
      struct Term {
        size_t edge;
        const MinNormConstraint* c;
        Eigen::VectorXd v;
      };
      std::vector<Term> terms;
      for (size_t i = 0; i < edges.size(); ++i) {
        const Eigen::VectorXd z = EdgeZ(g, pp, i, edges[i], xk.data());
        for (const auto& c : g.edge(edges[i]).nonconvex) terms.push_back({i, &c, c.M * z + c.m});
      }
      for (size_t k = 0; k < terms.size(); ++k) {
        Eigen::VectorXd dir = terms[k].v;
        if (dir.norm() < 1e-9) {
          // No direction here (e.g. two points that coincide): borrow the nearest one along the
          // path, else try +e_j, -e_j in turn over the iterations.
          dir.setZero();
          for (size_t d = 1; d < terms.size() && dir.norm() == 0.0; ++d)
            for (const long q : {static_cast<long>(k) - static_cast<long>(d), static_cast<long>(k + d)})
              if (q >= 0 && q < static_cast<long>(terms.size()) && terms[q].v.size() == dir.size() &&
                  terms[q].v.norm() >= 1e-9) {
                dir = terms[q].v;
                break;
              }
          if (dir.norm() == 0.0) {
            const int j = (iter / 2) % static_cast<int>(dir.size());
            dir = Eigen::VectorXd::Unit(dir.size(), j) * (iter % 2 == 0 ? 1.0 : -1.0);
          }
        }
        dir.normalize();
        const MinNormConstraint& c = *terms[k].c;
        const Eigen::RowVectorXd row = dir.transpose() * c.M;
        const int slack = cur.lp.AddVariable(0.0, kInf, tau);
        const int r = cur.lp.AddRow(c.r - dir.dot(c.m), kInf);
        for (int j = 0; j < row.size(); ++j) cur.lp.Add(r, EdgeCol(g, pp, edges, terms[k].edge, j), row(j));
        cur.lp.Add(r, slack, 1.0);
      }
      std::vector<double> xn;
      if (convex_solve(cur, &xn) != RestrictionOutcome::Status::kSolved) break;
      double slack_sum = 0;
      for (int j = pp.lp.num_cols(); j < cur.lp.num_cols(); ++j) slack_sum += xn[j];
      xk = xn;
      const double cost = PathCost(g, pp, edges, xk.data());
      if (slack_sum <= 1e-9) {
        ok = true;
        if (std::abs(previous - cost) <= 1e-9 * (1.0 + std::abs(cost))) break;
        previous = cost;
      }
    }
    xk.resize(pp.lp.num_cols());
    if (ok) x = xk;
    else out.nonconvex_satisfied = false;
  }
  out.points.resize(verts.size());
  for (size_t i = 0; i < verts.size(); ++i)
    out.points[i] = Eigen::Map<const Eigen::VectorXd>(x.data() + pp.offset[i],
                                                      g.vertex(verts[i]).set.dim());
  // Verify: every set and edge constraint within tolerance, else fall back to the LP point.
  auto feasible = [&](const std::vector<Eigen::VectorXd>& pts) {
    for (size_t i = 0; i < verts.size(); ++i)
      if (!g.vertex(verts[i]).set.Contains(pts[i], 1e-6)) return false;
    for (size_t i = 0; i < edges.size(); ++i) {
      Eigen::VectorXd z(pts[i].size() + pts[i + 1].size());
      z << pts[i], pts[i + 1];
      for (const auto& c : g.edge(edges[i]).constraints)
        if (!c.Contains(z, 1e-6)) return false;
    }
    return true;
  };
  if (!feasible(out.points)) {
    for (size_t i = 0; i < verts.size(); ++i)
      out.points[i] = Eigen::Map<const Eigen::VectorXd>(convex_x.data() + pp.offset[i],
                                                        g.vertex(verts[i]).set.dim());
    x = convex_x;
    if (nonconvex) out.nonconvex_satisfied = false;
    if (!feasible(out.points)) return out;  // the solver's point is not feasible: kFailed
  }
  if (nonconvex && out.nonconvex_satisfied) {
    for (size_t i = 0; i < edges.size(); ++i) {
      Eigen::VectorXd z(out.points[i].size() + out.points[i + 1].size());
      z << out.points[i], out.points[i + 1];
      for (const auto& nc : g.edge(edges[i]).nonconvex)
        if (nc.Margin(z) < -1e-6) out.nonconvex_satisfied = false;
    }
  }
  out.cost = PathCost(g, pp, edges, x.data());
  out.status = RestrictionOutcome::Status::kSolved;
  return out;
}

}  // namespace gcs::internal
