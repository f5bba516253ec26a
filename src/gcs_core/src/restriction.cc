#include "restriction.h"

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

double PathCost(const GraphOfConvexSets& g, const PathProgram& pp,
                const std::vector<EdgeId>& edges, const double* x) {
  double cost = 0.0;
  for (size_t i = 0; i < edges.size(); ++i) cost += g.EdgeCostValue(edges[i], EdgeZ(g, pp, i, edges[i], x));
  return cost;
}

// ---------------------------------------------------------------- Ipopt adapter
// min  lin.x + sum_e costs_e(z_e)   s.t. row_lo <= A x <= row_hi,
//      ||M z_e + m||^2 >= r^2 for each non-convex constraint (if enabled).
class PathNlp final : public Ipopt::TNLP {
 public:
  PathNlp(const GraphOfConvexSets& g, const PathProgram& pp, const std::vector<EdgeId>& edges,
          std::vector<double> x0, bool with_nonconvex)
      : g_(g), pp_(pp), edges_(edges), x0_(std::move(x0)) {
    for (size_t i = 0; i < edges.size(); ++i) {
      if (!with_nonconvex) break;
      const auto& nc = g.edge(edges[i]).nonconvex;
      for (size_t k = 0; k < nc.size(); ++k) nonconvex_.push_back({i, k});
    }
    // Jacobian: linear triplets, then a dense block per non-convex row.
    for (size_t k = 0; k < pp.lp.t_val.size(); ++k) {
      jrow_.push_back(pp.lp.t_row[k]);
      jcol_.push_back(pp.lp.t_col[k]);
    }
    for (size_t k = 0; k < nonconvex_.size(); ++k) {
      const auto [i, c] = nonconvex_[k];
      const int n = g.edge_dim(edges[i]);
      for (int j = 0; j < n; ++j) {
        jrow_.push_back(pp.lp.num_rows() + static_cast<int>(k));
        jcol_.push_back(Col(i, j));
      }
    }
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
    m = pp_.lp.num_rows() + static_cast<int>(nonconvex_.size());
    nnz_jac = static_cast<int>(jrow_.size());
    nnz_h = static_cast<int>(hrow_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int j = 0; j < n; ++j) {
      xl[j] = -1e19;
      xu[j] = 1e19;
    }
    const int ml = pp_.lp.num_rows();
    for (int i = 0; i < ml; ++i) {
      gl[i] = std::isinf(pp_.lp.row_lo[i]) ? -1e19 : pp_.lp.row_lo[i];
      gu[i] = std::isinf(pp_.lp.row_hi[i]) ? 1e19 : pp_.lp.row_hi[i];
    }
    for (int k = ml; k < m; ++k) {
      const auto [i, c] = nonconvex_[k - ml];
      const double r = g_.edge(edges_[i]).nonconvex[c].r;
      gl[k] = r > 0 ? r * r : -1e19;
      gu[k] = 1e19;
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
        const Eigen::VectorXd r = c.M.size() ? Eigen::VectorXd(c.M * z + c.m) : Eigen::VectorXd();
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
    const int ml = pp_.lp.num_rows();
    for (size_t k = 0; k < nonconvex_.size(); ++k) {
      const auto [i, c] = nonconvex_[k];
      const auto& nc = g_.edge(edges_[i]).nonconvex[c];
      gv[ml + k] = (nc.M * EdgeZ(g_, pp_, i, edges_[i], x) + nc.m).squaredNorm();
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(jrow_.begin(), jrow_.end(), iRow);
      std::copy(jcol_.begin(), jcol_.end(), jCol);
      return true;
    }
    const size_t nl = pp_.lp.t_val.size();
    std::copy(pp_.lp.t_val.begin(), pp_.lp.t_val.end(), values);
    size_t pos = nl;
    for (const auto& [i, c] : nonconvex_) {
      const auto& nc = g_.edge(edges_[i]).nonconvex[c];
      const Eigen::VectorXd grad =
          2.0 * nc.M.transpose() * (nc.M * EdgeZ(g_, pp_, i, edges_[i], x) + nc.m);
      for (int j = 0; j < grad.size(); ++j) values[pos++] = grad(j);
    }
    return static_cast<Ipopt::Index>(pos) == nele;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(hrow_.begin(), hrow_.end(), iRow);
      std::copy(hcol_.begin(), hcol_.end(), jCol);
      return true;
    }
    const int ml = pp_.lp.num_rows();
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
      for (size_t k = 0; k < nonconvex_.size(); ++k) {
        if (nonconvex_[k].first != i) continue;
        const auto& nc = g_.edge(edges_[i]).nonconvex[nonconvex_[k].second];
        H += lambda[ml + k] * 2.0 * nc.M.transpose() * nc.M;
      }
      for (int a = 0; a < H.rows(); ++a)
        for (int b = 0; b <= a; ++b) values[pos++] = H(a, b);
    }
    return true;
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
  int Col(size_t i, int j) const {
    const Edge& ed = g_.edge(edges_[i]);
    const int nu = g_.vertex(ed.u).set.dim();
    return j < nu ? pp_.offset[i] + j : pp_.offset[i + 1] + j - nu;
  }

  const GraphOfConvexSets& g_;
  const PathProgram& pp_;
  const std::vector<EdgeId>& edges_;
  std::vector<double> x0_;
  std::vector<std::pair<size_t, size_t>> nonconvex_;
  std::vector<int> jrow_, jcol_, hrow_, hcol_;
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
  RestrictionOutcome out;
  // 1. The linear part (exact when every cost is constant or linear).
  const LpSolution lp = SolveLp(pp.lp, time_limit_s, false);
  if (lp.status == LpStatus::kInfeasible) {
    out.status = RestrictionOutcome::Status::kInfeasible;
    return out;
  }
  if (lp.status != LpStatus::kOptimal) return out;
  std::vector<double> x = lp.x;
  // 2. Norm costs and non-convex constraints: Ipopt from the LP point.
  const bool nonconvex = with_nonconvex && pp.has_nonconvex;
  if (pp.has_norm_costs || nonconvex) {
    Ipopt::SmartPtr<PathNlp> nlp = new PathNlp(g, pp, edges, x, nonconvex);
    if (RunIpopt(Ipopt::GetRawPtr(nlp), options, time_limit_s)) {
      const double before = PathCost(g, pp, edges, x.data());
      const double after = PathCost(g, pp, edges, nlp->solution.data());
      // Accept Ipopt's point if it is feasible (checked below) and not worse, or if the
      // non-convex constraints need it.
      if (after <= before + 1e-12 || nonconvex) x = nlp->solution;
    } else if (!pp.has_norm_costs) {
      out.nonconvex_satisfied = false;  // keep the convex point, report the failure
    }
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
      out.points[i] = Eigen::Map<const Eigen::VectorXd>(lp.x.data() + pp.offset[i],
                                                        g.vertex(verts[i]).set.dim());
    x = lp.x;
    if (nonconvex) out.nonconvex_satisfied = false;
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
