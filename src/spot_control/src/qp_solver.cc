#include "spot_control/qp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>

#include "wall_seconds.h"

namespace spot_control {

namespace {

using Clock = std::chrono::steady_clock;

using internal::Seconds;

std::string SizeMessage(const std::string& what, long expected, long got) {
  return "QpProblem: " + what + " expected " + std::to_string(expected) + ", got " +
         std::to_string(got);
}

double InfNorm(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

/// OSQP-style polish (QpSolverOptions::polish) of r at the unscaled iterate (r.x, r.y, z), with
/// a few primal-dual active-set corrections: rows whose multiplier comes out with the wrong sign
/// leave the set, violated rows join it, until the set is stable (at most kPolishRounds).
void Polish(const QpProblem& p, const Eigen::VectorXd& z, QpResult& r, double tol) {
  constexpr int kPolishRounds = 8;
  const int n = p.num_variables();
  const int m = p.num_constraints();
  // side[i]: 0 inactive, -1 at l, +1 at u.
  std::vector<int> side(static_cast<std::size_t>(m), 0);
  for (int i = 0; i < m; ++i) {
    if (std::isfinite(p.l[i]) && r.y[i] < 0 && z[i] - p.l[i] < -r.y[i]) side[static_cast<std::size_t>(i)] = -1;
    if (std::isfinite(p.u[i]) && r.y[i] > 0 && p.u[i] - z[i] < r.y[i]) side[static_cast<std::size_t>(i)] = 1;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(p.H);
  if (llt.info() != Eigen::Success) return;  // H only semidefinite: no polish
  const Eigen::VectorXd x_free = -llt.solve(p.g);
  for (int round = 0; round < kPolishRounds; ++round) {
    std::vector<int> rows;
    for (int i = 0; i < m; ++i) {
      if (side[static_cast<std::size_t>(i)] != 0) rows.push_back(i);
    }
    const int a = static_cast<int>(rows.size());
    Eigen::VectorXd x = x_free;
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(a);
    if (a > 0) {
      Eigen::MatrixXd CA(a, n);
      Eigen::VectorXd b(a);
      for (int k = 0; k < a; ++k) {
        const int i = rows[static_cast<std::size_t>(k)];
        CA.row(k) = p.C.row(i);
        b[k] = side[static_cast<std::size_t>(i)] < 0 ? p.l[i] : p.u[i];
      }
      const Eigen::MatrixXd HinvCt = llt.solve(CA.transpose());
      const Eigen::MatrixXd S = CA * HinvCt;
      const Eigen::VectorXd res0 = CA * x - b;
      Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
      if (ldlt.info() != Eigen::Success) return;
      lambda = ldlt.solve(res0);  // C_A (x_free - H^-1 C_A' lambda) = b
      if (!lambda.allFinite() ||
          (S * lambda - res0).lpNorm<Eigen::Infinity>() > 1e-8 * (1.0 + InfNorm(res0))) {
        return;  // dependent active rows
      }
      x -= HinvCt * lambda;
    }
    bool changed = false;
    Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
    for (int k = 0; k < a; ++k) {
      const int i = rows[static_cast<std::size_t>(k)];
      y[i] = lambda[k];
      if (side[static_cast<std::size_t>(i)] * lambda[k] < -tol) {  // pulls away from its bound
        side[static_cast<std::size_t>(i)] = 0;
        changed = true;
      }
    }
    const Eigen::VectorXd cx = p.C * x;
    double prim = 0.0;
    for (int i = 0; i < m; ++i) {
      const double viol = std::max(p.l[i] - cx[i], cx[i] - p.u[i]);
      prim = std::max(prim, viol);
      if (side[static_cast<std::size_t>(i)] == 0 && viol > tol * (1.0 + std::abs(cx[i]))) {
        side[static_cast<std::size_t>(i)] = cx[i] < p.l[i] ? -1 : 1;
        changed = true;
      }
    }
    if (changed) continue;
    const double dual = InfNorm(p.H * x + p.g + p.C.transpose() * y);
    if (prim > std::max(r.primal_residual, tol) || dual > std::max(r.dual_residual, tol)) return;
    r.x = x;
    r.y = y;
    r.primal_residual = prim;
    r.dual_residual = dual;
    r.polished = true;
    r.active_rows = a;
    return;
  }
}

}  // namespace

std::string QpStatusName(QpStatus s) {
  switch (s) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kNotConvex: return "not_convex";
  }
  return "unknown";
}

double QpProblem::Objective(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return 0.5 * x.dot(H * x) + g.dot(x);
}

void QpProblem::Validate() const {
  const long n = g.size();
  const long m = l.size();
  if (H.rows() != n || H.cols() != n) throw std::invalid_argument(SizeMessage("H rows/cols", n, H.rows()));
  if (C.cols() != n) throw std::invalid_argument(SizeMessage("C columns", n, C.cols()));
  if (C.rows() != m) throw std::invalid_argument(SizeMessage("C rows", m, C.rows()));
  if (u.size() != m) throw std::invalid_argument(SizeMessage("u size", m, u.size()));
  if (!H.allFinite() || !g.allFinite()) throw std::invalid_argument("QpProblem: H and g must be finite");
  for (int k = 0; k < C.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, k); it; ++it) {
      if (!std::isfinite(it.value())) throw std::invalid_argument("QpProblem: C must be finite");
    }
  }
  for (long i = 0; i < m; ++i) {
    if (std::isnan(l[i]) || std::isnan(u[i]) || l[i] > u[i]) {
      throw std::invalid_argument("QpProblem: bounds of row " + std::to_string(i) +
                                  " must satisfy l <= u (no NaN)");
    }
  }
}

QpSolver::QpSolver(const QpSolverOptions& o) : options_(o) {
  if (!(o.eps_abs >= 0) || !(o.eps_rel >= 0) || (o.eps_abs == 0 && o.eps_rel == 0)) {
    throw std::invalid_argument("QpSolverOptions: eps_abs, eps_rel must be >= 0, not both 0");
  }
  if (o.max_iterations < 1 || o.check_interval < 1) {
    throw std::invalid_argument("QpSolverOptions: max_iterations and check_interval must be >= 1");
  }
  if (!(o.rho > 0) || !(o.sigma > 0) || !std::isfinite(o.rho) || !std::isfinite(o.sigma)) {
    throw std::invalid_argument("QpSolverOptions: rho and sigma must be finite and > 0");
  }
  if (!(o.alpha > 0 && o.alpha < 2)) throw std::invalid_argument("QpSolverOptions: alpha must be in (0, 2)");
  if (!(o.rho_refactor_ratio >= 1)) {
    throw std::invalid_argument("QpSolverOptions: rho_refactor_ratio must be >= 1");
  }
}

QpResult QpSolver::Solve(const QpProblem& p, const Eigen::VectorXd* x0, const Eigen::VectorXd* y0) {
  const auto t_start = Clock::now();
  p.Validate();
  const int n = p.num_variables();
  const int m = p.num_constraints();
  if (x0 && x0->size() != n) throw std::invalid_argument(SizeMessage("warm start x", n, x0->size()));
  if (y0 && y0->size() != m) throw std::invalid_argument(SizeMessage("warm start y", m, y0->size()));
  const QpSolverOptions& o = options_;
  QpResult r;

  // Equilibration: x = D xs, rows E C D.
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  Eigen::VectorXd e = Eigen::VectorXd::Ones(m);
  if (o.scaling) {
    for (int j = 0; j < n; ++j) {
      const double h = p.H(j, j);
      if (h > 1e-12) d[j] = 1.0 / std::sqrt(h);
    }
  }
  Eigen::SparseMatrix<double> Cs = p.C * d.asDiagonal();
  if (o.scaling && m > 0) {
    Eigen::VectorXd row_sq = Eigen::VectorXd::Zero(m);
    for (int k = 0; k < Cs.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(Cs, k); it; ++it) {
        row_sq[it.row()] += it.value() * it.value();
      }
    }
    for (int i = 0; i < m; ++i) {
      if (row_sq[i] > 1e-24) e[i] = 1.0 / std::sqrt(row_sq[i]);
    }
    Cs = e.asDiagonal() * Cs;
  }
  const Eigen::SparseMatrix<double> CsT = Cs.transpose();
  const Eigen::MatrixXd Hs = d.asDiagonal() * p.H * d.asDiagonal();
  const Eigen::VectorXd gs = d.cwiseProduct(p.g);
  Eigen::VectorXd ls(m), us(m);
  for (int i = 0; i < m; ++i) {
    ls[i] = std::isfinite(p.l[i]) ? e[i] * p.l[i] : -std::numeric_limits<double>::infinity();
    us[i] = std::isfinite(p.u[i]) ? e[i] * p.u[i] : std::numeric_limits<double>::infinity();
  }

  // Per-row rho: equality rows stiffer, free rows nearly zero (OSQP's choice).
  double rho = o.warm_start_rho && x0 && last_rho_ > 0 ? last_rho_ : o.rho;
  Eigen::VectorXd rho_row(m);
  auto set_rho = [&](double value) {
    for (int i = 0; i < m; ++i) {
      if (!std::isfinite(ls[i]) && !std::isfinite(us[i])) {
        rho_row[i] = 1e-6;
      } else if (us[i] - ls[i] < 1e-9) {
        rho_row[i] = 1e3 * value;
      } else {
        rho_row[i] = value;
      }
    }
  };
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::MatrixXd M(n, n);
  auto factor = [&]() {
    M = Hs;
    M.diagonal().array() += o.sigma;
    if (m > 0) M += Eigen::MatrixXd(CsT * rho_row.asDiagonal() * Cs);
    llt.compute(M);
    ++r.factorizations;
    return llt.info() == Eigen::Success;
  };
  set_rho(rho);
  if (!factor()) {
    r.status = QpStatus::kNotConvex;
    r.x = Eigen::VectorXd::Zero(n);
    r.y = Eigen::VectorXd::Zero(m);
    r.solve_time = Seconds(t_start, Clock::now());
    return r;
  }

  Eigen::VectorXd x = x0 ? Eigen::VectorXd(x0->cwiseQuotient(d)) : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd y = y0 ? Eigen::VectorXd(y0->cwiseQuotient(e)) : Eigen::VectorXd::Zero(m);
  Eigen::VectorXd z = (Cs * x).cwiseMax(ls).cwiseMin(us);
  Eigen::VectorXd xt(n), zt(m), zh(m), rhs(n), Cx(m), Hx(n), CTy(n);
  r.setup_time = Seconds(t_start, Clock::now());

  auto unscaled_residuals = [&](double* rp, double* rd, double* ep, double* ed) {
    Cx.noalias() = Cs * x;
    Hx.noalias() = Hs * x;
    CTy.noalias() = CsT * y;
    const Eigen::VectorXd prim = (Cx - z).cwiseQuotient(e);
    const Eigen::VectorXd dual = (Hx + gs + CTy).cwiseQuotient(d);
    *rp = InfNorm(prim);
    *rd = InfNorm(dual);
    *ep = o.eps_abs + o.eps_rel * std::max(InfNorm(Cx.cwiseQuotient(e)), InfNorm(z.cwiseQuotient(e)));
    *ed = o.eps_abs + o.eps_rel * std::max({InfNorm(Hx.cwiseQuotient(d)),
                                            InfNorm(CTy.cwiseQuotient(d)), InfNorm(p.g)});
  };

  r.status = QpStatus::kMaxIterations;
  int it = 0;
  while (it < o.max_iterations) {
    ++it;
    rhs = o.sigma * x - gs;
    if (m > 0) rhs.noalias() += CsT * (rho_row.cwiseProduct(z) - y);
    xt = llt.solve(rhs);
    zt.noalias() = Cs * xt;
    x = o.alpha * xt + (1.0 - o.alpha) * x;
    zh = o.alpha * zt + (1.0 - o.alpha) * z;
    const Eigen::VectorXd z_new = (zh + y.cwiseQuotient(rho_row)).cwiseMax(ls).cwiseMin(us);
    y += rho_row.cwiseProduct(zh - z_new);
    z = z_new;
    if (it % o.check_interval != 0 && it != o.max_iterations) continue;
    double rp, rd, ep, ed;
    unscaled_residuals(&rp, &rd, &ep, &ed);
    r.primal_residual = rp;
    r.dual_residual = rd;
    if (rp <= ep && rd <= ed) {
      r.status = QpStatus::kSolved;
      break;
    }
    if (o.adaptive_rho && m > 0) {
      // Scaled residuals, normalized as in OSQP.
      const double sp = InfNorm(Cx - z) / std::max({InfNorm(Cx), InfNorm(z), 1e-12});
      const double sd = InfNorm(Hx + gs + CTy) / std::max({InfNorm(Hx), InfNorm(CTy), InfNorm(gs), 1e-12});
      const double rho_new = std::clamp(rho * std::sqrt(sp / std::max(sd, 1e-12)), 1e-6, 1e6);
      if (rho_new > rho * o.rho_refactor_ratio || rho_new < rho / o.rho_refactor_ratio) {
        rho = rho_new;
        set_rho(rho);
        if (!factor()) {
          r.status = QpStatus::kNotConvex;
          break;
        }
      }
    }
  }
  r.iterations = it;
  r.rho = rho;
  r.x = d.cwiseProduct(x);
  r.y = e.cwiseProduct(y);
  if (o.polish && r.status == QpStatus::kSolved) Polish(p, z.cwiseQuotient(e), r, o.polish_tolerance);
  last_rho_ = rho;
  r.objective = p.Objective(r.x);
  r.solve_time = Seconds(t_start, Clock::now());
  return r;
}

}  // namespace spot_control
