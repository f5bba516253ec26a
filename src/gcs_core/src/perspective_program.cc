#include "perspective_program.h"

#include "bounds.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

namespace gcs::internal {
namespace {

// Rows  A w <= b phi  and  C w = d phi,  where w occupies columns [w0, w0 + dim).
void AddScaledSet(LinearProgram& lp, const Polytope& set, int w0, int phi) {
  for (int i = 0; i < set.num_inequalities(); ++i) {
    const int row = lp.AddRow(-kInf, 0.0);
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, w0 + j, set.A()(i, j));
    lp.Add(row, phi, -set.b()(i));
  }
  for (int i = 0; i < set.num_equalities(); ++i) {
    const int row = lp.AddRow(0.0, 0.0);
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, w0 + j, set.C()(i, j));
    lp.Add(row, phi, -set.d()(i));
  }
}

// Edge constraint over [y; z], y and z in separate column blocks; inequalities marked in `skip`
// (if not empty) are left out.
void AddScaledEdgeSet(LinearProgram& lp, const Polytope& set, int nu, int y0, int z0, int phi,
                      const std::vector<bool>& skip) {
  auto col = [&](int j) { return j < nu ? y0 + j : z0 + (j - nu); };
  for (int i = 0; i < set.num_inequalities(); ++i) {
    if (!skip.empty() && skip[i]) continue;
    const int row = lp.AddRow(-kInf, 0.0);
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, col(j), set.A()(i, j));
    lp.Add(row, phi, -set.b()(i));
  }
  for (int i = 0; i < set.num_equalities(); ++i) {
    const int row = lp.AddRow(0.0, 0.0);
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, col(j), set.C()(i, j));
    lp.Add(row, phi, -set.d()(i));
  }
}

}  // namespace

std::vector<std::vector<bool>> RedundantEdgeRows(const GraphOfConvexSets& g, EdgeId e,
                                                 const Eigen::VectorXd& box_lo,
                                                 const Eigen::VectorXd& box_hi) {
  const Edge& ed = g.edge(e);
  Eigen::VectorXd lo = box_lo, hi = box_hi;
  // Two sweeps through the equalities only (they stay in the program), which carry bounds from
  // one endpoint to the other. Not through the inequalities: a row must not be tested on a box
  // it tightened itself.
  for (int sweep = 0; sweep < 2; ++sweep)
    for (const auto& c : ed.constraints)
      if (!PropagateRows(c.C(), c.d(), 0, 1.0, &lo, &hi) || !PropagateRows(c.C(), c.d(), 0, -1.0, &lo, &hi)) {
        // No point meets the rows (an edge the graph should not hold): keep everything.
        std::vector<std::vector<bool>> none;
        for (const auto& cc : ed.constraints) none.emplace_back(cc.num_inequalities(), false);
        return none;
      }
  std::vector<std::vector<bool>> redundant;
  for (const auto& c : ed.constraints) {
    std::vector<bool> r(c.num_inequalities(), false);
    for (int i = 0; i < c.num_inequalities(); ++i) {
      double top = 0.0;  // max of A_i w over the box
      for (int j = 0; j < c.dim() && std::isfinite(top); ++j) {
        const double a = c.A()(i, j);
        if (a > 0) top += a * hi(j);
        else if (a < 0) top += a * lo(j);
      }
      r[i] = std::isfinite(top) && top <= c.b()(i);
    }
    redundant.push_back(std::move(r));
  }
  return redundant;
}

PerspectiveProgram BuildPerspectiveProgram(const GraphOfConvexSets& g, VertexId s, VertexId t,
                                           const std::vector<bool>& active,
                                           const ProgramOptions& options, int* dropped_rows) {
  const bool binary = options.binary;
  const bool two_cycle_cuts = options.two_cycle_cuts;
  const bool spatial_two_cycle_cuts = options.spatial_two_cycle_cuts;
  if (dropped_rows != nullptr) *dropped_rows = 0;
  // The vertex sets without their redundant rows (one LP per row; each set's rows then enter
  // the program once per incident edge), and their bounding boxes for the column bounds and the
  // redundant edge rows (2 dim LPs per vertex).
  std::vector<std::optional<Polytope>> reduced(g.num_vertices());
  auto set_of = [&](VertexId v) -> const Polytope& {
    if (!options.drop_redundant_rows) return g.vertex(v).set;
    if (!reduced[v] && options.deadline.expired()) reduced[v] = g.vertex(v).set;
    if (!reduced[v]) {
      reduced[v] = g.vertex(v).set.WithoutRedundantRows();
      if (dropped_rows != nullptr)
        *dropped_rows += g.vertex(v).set.num_inequalities() - reduced[v]->num_inequalities();
    }
    return *reduced[v];
  };
  std::vector<std::optional<std::pair<Eigen::VectorXd, Eigen::VectorXd>>> boxes(g.num_vertices());
  auto box = [&](VertexId v) -> const std::pair<Eigen::VectorXd, Eigen::VectorXd>& {
    if (!boxes[v]) {
      auto b = set_of(v).BoundingBox();
      const int n = g.vertex(v).set.dim();
      // An empty set: infinite box (nothing dropped; the program itself proves the emptiness).
      boxes[v] = b ? *b : std::make_pair(Eigen::VectorXd::Constant(n, -kInf), Eigen::VectorXd::Constant(n, kInf));
    }
    return *boxes[v];
  };
  PerspectiveProgram p;
  LinearProgram& lp = p.lp;
  const int E = g.num_edges();
  p.phi.assign(E, -1);
  p.y0.assign(E, -1);
  p.z0.assign(E, -1);

  for (EdgeId e = 0; e < E; ++e) {
    if (!active[e]) continue;
    const Edge& ed = g.edge(e);
    const int nu = g.vertex(ed.u).set.dim(), nv = g.vertex(ed.v).set.dim();
    double constant = 0.0;
    for (const auto& c : ed.costs)
      if (c.kind == EdgeCost::Kind::kConstant || c.kind == EdgeCost::Kind::kLinear) constant += c.c;
    p.phi[e] = lp.AddVariable(0.0, 1.0, constant, binary);
    // y = phi x_u with phi in [0, 1] and x_u in its set's box: implied bounds
    // (LinearProgram::implied_lo), for the barrier and the Lagrangian bound.
    const auto& bu = box(ed.u);
    const auto& bv = box(ed.v);
    p.y0[e] = lp.num_cols();
    for (int j = 0; j < nu; ++j) lp.AddVariable(-kInf, kInf);
    p.z0[e] = lp.num_cols();
    for (int j = 0; j < nv; ++j) lp.AddVariable(-kInf, kInf);
    lp.implied_lo.resize(lp.num_cols(), -kInf);
    lp.implied_hi.resize(lp.num_cols(), kInf);
    for (int j = 0; j < nu; ++j) {
      lp.implied_lo[p.y0[e] + j] = std::min(0.0, bu.first(j));
      lp.implied_hi[p.y0[e] + j] = std::max(0.0, bu.second(j));
    }
    for (int j = 0; j < nv; ++j) {
      lp.implied_lo[p.z0[e] + j] = std::min(0.0, bv.first(j));
      lp.implied_hi[p.z0[e] + j] = std::max(0.0, bv.second(j));
    }
    for (int k = 0; k < static_cast<int>(ed.costs.size()); ++k) {
      const EdgeCost& c = ed.costs[k];
      if (c.kind == EdgeCost::Kind::kLinear) {
        for (int j = 0; j < nu + nv; ++j)
          lp.obj[j < nu ? p.y0[e] + j : p.z0[e] + j - nu] += c.a(j);
      } else if (c.kind == EdgeCost::Kind::kSquaredNorm || c.kind == EdgeCost::Kind::kNorm) {
        const int ell = lp.AddVariable(0.0, kInf, 1.0);
        p.norm_terms.push_back({e, k, ell});
      }
    }
    AddScaledSet(lp, set_of(ed.u), p.y0[e], p.phi[e]);
    AddScaledSet(lp, set_of(ed.v), p.z0[e], p.phi[e]);
    std::vector<std::vector<bool>> skip(ed.constraints.size());
    if (options.drop_redundant_rows && !ed.constraints.empty() && !options.deadline.expired()) {
      Eigen::VectorXd lo(nu + nv), hi(nu + nv);
      lo << bu.first, bv.first;
      hi << bu.second, bv.second;
      skip = RedundantEdgeRows(g, e, lo, hi);
      if (dropped_rows != nullptr)
        for (const auto& r : skip) *dropped_rows += static_cast<int>(std::count(r.begin(), r.end(), true));
    }
    for (size_t k = 0; k < ed.constraints.size(); ++k)
      AddScaledEdgeSet(lp, ed.constraints[k], nu, p.y0[e], p.z0[e], p.phi[e], skip[k]);
  }

  for (VertexId v = 0; v < g.num_vertices(); ++v) {
    const Vertex& vx = g.vertex(v);
    const double rhs = (v == s ? 1.0 : 0.0) - (v == t ? 1.0 : 0.0);
    // Flow conservation.
    const int flow = lp.AddRow(rhs, rhs);
    for (EdgeId e : vx.out)
      if (active[e]) lp.Add(flow, p.phi[e], 1.0);
    for (EdgeId e : vx.in)
      if (active[e]) lp.Add(flow, p.phi[e], -1.0);
    // Degree: at most one unit enters.
    if (v != s) {
      const int deg = lp.AddRow(-kInf, 1.0);
      for (EdgeId e : vx.in)
        if (active[e]) lp.Add(deg, p.phi[e], 1.0);
    }
    // Spatial conservation.
    if (v != s && v != t) {
      for (int j = 0; j < vx.set.dim(); ++j) {
        const int row = lp.AddRow(0.0, 0.0);
        for (EdgeId e : vx.in)
          if (active[e]) lp.Add(row, p.z0[e] + j, 1.0);
        for (EdgeId e : vx.out)
          if (active[e]) lp.Add(row, p.y0[e] + j, -1.0);
      }
    }
  }

  if (two_cycle_cuts) {
    // For each pair u->v, v->u, at each endpoint w (not s or t): the flow through w covers both,
    // and the remaining spatial flow stays in the scaled set of w.
    // Relaxation: the flow through w, sum of phi over w's out-edges, is one column p_w defined
    // by one row; each cut is then p_w - phi_1 - phi_2 >= 0, three entries instead of w's
    // out-degree. The same LP (p_w is a projection) with a sparser barrier normal matrix.
    std::vector<int>& through = p.through;
    through.assign(g.num_vertices(), -1);
    auto through_column = [&](VertexId w) {
      if (through[w] < 0) {
        through[w] = lp.AddVariable(0.0, kInf);
        const int def = lp.AddRow(0.0, 0.0);
        lp.Add(def, through[w], 1.0);
        for (EdgeId e : g.vertex(w).out)
          if (active[e]) lp.Add(def, p.phi[e], -1.0);
      }
      return through[w];
    };
    // Into the program, or held back for the solver to add when violated (lazy).
    auto emit = [&](SparseRow&& row) {
      if (options.lazy_two_cycle_cuts) {
        p.lazy_rows.push_back(std::move(row));
        return;
      }
      const int r = lp.AddRow(row.lo, row.hi);
      for (size_t k = 0; k < row.cols.size(); ++k) lp.Add(r, row.cols[k], row.vals[k]);
    };
    std::map<std::pair<VertexId, VertexId>, EdgeId> by_ends;
    for (EdgeId e = 0; e < E; ++e)
      if (active[e]) by_ends.emplace(std::make_pair(g.edge(e).u, g.edge(e).v), e);
    for (const auto& [ends, e1] : by_ends) {
      if (ends.first > ends.second) continue;
      const auto it = by_ends.find({ends.second, ends.first});
      if (it == by_ends.end()) continue;
      const EdgeId e2 = it->second;
      for (const VertexId w : {ends.first, ends.second}) {
        if (w == s || w == t) continue;
        const Vertex& vx = g.vertex(w);
        const EdgeId out_e = (g.edge(e1).u == w) ? e1 : e2;  // w is the tail
        const EdgeId in_e = (out_e == e1) ? e2 : e1;          // w is the head
        SparseRow scal;  // p_w - phi_1 - phi_2 >= 0
        scal.lo = 0.0;
        if (binary) {
          // The MIP keeps the plain form, sum_out phi - phi_1 - phi_2 >= 0: Cbc's dual simplex
          // does not suffer from the density, and its cuts and heuristics see the flows only.
          for (EdgeId e : vx.out)
            if (active[e]) {
              scal.cols.push_back(p.phi[e]);
              scal.vals.push_back(1.0);
            }
          scal.cols.insert(scal.cols.end(), {p.phi[e1], p.phi[e2]});
          scal.vals.insert(scal.vals.end(), {-1.0, -1.0});
        } else {
          scal.cols = {through_column(w), p.phi[e1], p.phi[e2]};
          scal.vals = {1.0, -1.0, -1.0};
        }
        emit(std::move(scal));
        if (binary || !spatial_two_cycle_cuts) continue;
        // A q <= b (p_w - phi1 - phi2), q = sum y_out - y_out_e - z_in_e.
        const Polytope& X = set_of(w);
        auto spatial_row = [&](const Eigen::RowVectorXd& a, double rhs, bool equality) {
          SparseRow row;
          row.lo = equality ? 0.0 : -kInf;
          row.hi = 0.0;
          auto add = [&](int col, double v) {
            if (v == 0.0) return;
            row.cols.push_back(col);
            row.vals.push_back(v);
          };
          for (int j = 0; j < X.dim(); ++j) {
            for (EdgeId e : vx.out)
              if (active[e] && e != out_e) add(p.y0[e] + j, a(j));
            add(p.z0[in_e] + j, -a(j));
          }
          for (EdgeId e : vx.out)
            if (active[e] && e != out_e) add(p.phi[e], -rhs);
          add(p.phi[in_e], rhs);
          emit(std::move(row));
        };
        for (int i = 0; i < X.num_inequalities(); ++i) spatial_row(X.A().row(i), X.b()(i), false);
        for (int i = 0; i < X.num_equalities(); ++i) spatial_row(X.C().row(i), X.d()(i), true);
      }
    }
  }
  lp.implied_lo.resize(lp.num_cols(), -kInf);  // the columns added after the edges' blocks
  lp.implied_hi.resize(lp.num_cols(), kInf);
  return p;
}

std::vector<SparseRow> TakeViolatedLazyRows(PerspectiveProgram* p, const std::vector<double>& x,
                                            double tol) {
  std::vector<SparseRow> violated, kept;
  for (auto& row : p->lazy_rows) {
    double v = 0.0;
    for (size_t k = 0; k < row.cols.size(); ++k) v += row.vals[k] * x[row.cols[k]];
    const bool bad = (std::isfinite(row.lo) && v < row.lo - tol * (1.0 + std::abs(row.lo))) ||
                     (std::isfinite(row.hi) && v > row.hi + tol * (1.0 + std::abs(row.hi)));
    (bad ? violated : kept).push_back(std::move(row));
  }
  p->lazy_rows = std::move(kept);
  return violated;
}

Eigen::VectorXd EdgeVariable(const GraphOfConvexSets& g, const PerspectiveProgram& p, EdgeId e,
                             const std::vector<double>& x) {
  const Edge& ed = g.edge(e);
  const int nu = g.vertex(ed.u).set.dim(), nv = g.vertex(ed.v).set.dim();
  Eigen::VectorXd w(nu + nv);
  for (int j = 0; j < nu; ++j) w(j) = x[p.y0[e] + j];
  for (int j = 0; j < nv; ++j) w(nu + j) = x[p.z0[e] + j];
  return w;
}

SparseRow TangentCut(const GraphOfConvexSets& g, const PerspectiveProgram& p, int k,
                     const Eigen::VectorXd& z0) {
  const auto& term = p.norm_terms[k];
  const Edge& ed = g.edge(term.edge);
  const EdgeCost& c = ed.costs[term.cost];
  const int nu = g.vertex(ed.u).set.dim();
  const Eigen::VectorXd r0 = c.M * z0 + c.m;
  Eigen::VectorXd coef_w;  // ell >= coef_w . w + coef_phi phi
  double coef_phi;
  if (c.kind == EdgeCost::Kind::kSquaredNorm) {
    coef_w = 2.0 * c.M.transpose() * r0;
    coef_phi = 2.0 * r0.dot(c.m) - r0.squaredNorm();
  } else {
    const double n = r0.norm();
    const Eigen::VectorXd gdir = n > 1e-12 ? Eigen::VectorXd(r0 / n) : Eigen::VectorXd::Zero(r0.size());
    coef_w = c.M.transpose() * gdir;
    coef_phi = gdir.dot(c.m);
  }
  SparseRow row;
  row.lo = 0.0;
  row.cols.push_back(term.ell);
  row.vals.push_back(1.0);
  for (int j = 0; j < coef_w.size(); ++j) {
    if (coef_w(j) == 0.0) continue;
    row.cols.push_back(j < nu ? p.y0[term.edge] + j : p.z0[term.edge] + j - nu);
    row.vals.push_back(-coef_w(j));
  }
  if (coef_phi != 0.0) {
    row.cols.push_back(p.phi[term.edge]);
    row.vals.push_back(-coef_phi);
  }
  return row;
}

std::vector<SparseRow> ViolatedCuts(const GraphOfConvexSets& g, const PerspectiveProgram& p,
                                    const std::vector<double>& x, double tol, double* gap) {
  std::vector<SparseRow> cuts;
  double total = 0.0;
  for (int k = 0; k < static_cast<int>(p.norm_terms.size()); ++k) {
    const auto& term = p.norm_terms[k];
    const double phi = std::max(x[p.phi[term.edge]], 0.0);
    if (phi < 1e-7) continue;  // an unused edge: its perspective term is zero up to round-off
    const EdgeCost& c = g.edge(term.edge).costs[term.cost];
    const Eigen::VectorXd w = EdgeVariable(g, p, term.edge, x);
    const Eigen::VectorXd r = c.M * w + c.m * phi;
    double value;
    if (c.kind == EdgeCost::Kind::kSquaredNorm)
      value = r.squaredNorm() / phi;
    else
      value = r.norm();
    const double ell = x[term.ell];
    const double shortfall = value - ell;
    if (shortfall > tol * (1.0 + std::abs(value))) {
      total += shortfall;
      const Eigen::VectorXd z0 = w / phi;
      cuts.push_back(TangentCut(g, p, k, z0));
    }
  }
  if (gap != nullptr) *gap = total;
  return cuts;
}

}  // namespace gcs::internal
