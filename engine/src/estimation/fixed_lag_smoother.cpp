#include "estimation/fixed_lag_smoother.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

namespace kestrel {

FixedLagSmoother::FixedLagSmoother(const Params& solver, FixedLagOptions options) : options_(std::move(options)) {
  solver_options_.max_iterations = options_.max_iterations;
  solver_options_.max_time_s = options_.max_time_s;
  solver_options_.initial_trust_region_radius = options_.initial_trust_region_radius;
  solver_options_.function_tolerance =
      options_.function_tolerance > 0 ? options_.function_tolerance : solver.Double("function_tolerance");
  solver_options_.gradient_tolerance = solver.Double("gradient_tolerance");
  solver_options_.parameter_tolerance = solver.Double("parameter_tolerance");
}

FixedLagSmoother::~FixedLagSmoother() = default;

bool FixedLagSmoother::IsMarginalized(const StateRef& s) const {
  return s.body >= 0 && s.body < static_cast<int>(first_live_.size()) && s.index < first_live_[s.body];
}

int FixedLagSmoother::window_states() const {
  int n = 0;
  for (std::size_t b = 0; b < first_live_.size(); ++b) n += registered_[b] - first_live_[b];
  return n;
}

void FixedLagSmoother::RegisterState(Graph& graph, const StateRef& s) {
  while (s.index >= registered_[s.body]) {
    StateRef r{s.body, registered_[s.body]};
    StateBlocks& blocks = graph.Blocks(r);
    const bool position_only = graph.body(s.body).position_only;
    for (int k = 0; k < StateBlocks::kNumBlocks; ++k) owner_[blocks.Block(k)] = {r, k, position_only};
    ++registered_[s.body];
  }
}

BlockInfo FixedLagSmoother::Info(double* block) const {
  if (auto v = variable_blocks_.find(block); v != variable_blocks_.end()) return v->second;
  BlockInfo b;
  b.data = block;
  auto it = owner_.find(block);
  if (it == owner_.end()) return b;  // not a window block: held constant
  b.ambient = StateBlocks::kAmbientSizes[it->second.block];
  b.quaternion = it->second.block == 0;
  b.tangent = it->second.position_only && it->second.block != 1 ? 0 : 3;
  return b;
}

void FixedLagSmoother::AddNewFactors(Graph& graph) {
  if (first_live_.size() < static_cast<std::size_t>(graph.NumBodies())) {
    first_live_.resize(graph.NumBodies(), 0);
    registered_.resize(graph.NumBodies(), 0);
    held_.resize(graph.NumBodies(), -1);
  }
  for (; next_factor_ < graph.NumFactors(); ++next_factor_) {
    GraphFactor& f = graph.factor(next_factor_);
    bool late = false;
    for (const auto& s : f.states) late = late || IsMarginalized(s);
    if (late) {  // the engine checks before adding (fixed_lag); the batch's pass leaves them to the batch
      ++dropped_factors_;
      if (options_.release) f.cost.reset();  // never used: its states may leave the graph
      continue;
    }
    for (const auto& s : f.states) RegisterState(graph, s);
    // Variables stay in the window for good: never marginalised, their information
    // gathers in the priors of the states that leave.
    for (int id : f.variables) {
      GraphVariable& v = graph.variable(id);
      if (variable_blocks_.count(v.value.data())) continue;
      BlockInfo bi;
      bi.data = v.value.data();
      bi.ambient = v.ambient;
      bi.quaternion = v.info.kind == VariableKind::kRotation;
      bi.tangent = v.info.fixed ? 0 : v.info.dim;
      bi.shared = true;
      variable_blocks_[bi.data] = bi;
    }
    if (f.rejected) continue;
    if (options_.min_epochs > 0 && is_epoch_ && is_epoch_(f)) {
      epochs_.insert(f.stamp);
      while (static_cast<int>(epochs_.size()) > options_.min_epochs) epochs_.erase(epochs_.begin());
    }
    Active a;
    a.factor = static_cast<int>(next_factor_);
    a.states = f.states;
    active_.push_back(std::move(a));
    if (f.gate > 0) fresh_.push_back(static_cast<int>(next_factor_));
  }
  // Every body's newest state is in the window, even with no factor yet.
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const auto& st = graph.States(b);
    if (!st.empty()) RegisterState(graph, st.back().ref);
  }
}

SolveReport FixedLagSmoother::SolveWindow(Graph& graph) {
  std::vector<const Active*> all;
  for (const auto& a : active_) all.push_back(&a);
  return window_solver_.Solve(Terms(graph, all), [this](double* b) { return SolveInfo(b); }, solver_options_);
}

bool FixedLagSmoother::Gate(Graph& graph) {
  bool changed = false;
  std::vector<int> still_rejected;
  for (int i : rejected_live_) {  // re-admit what fits the new estimate
    GraphFactor& f = graph.factor(i);
    const double chi2 = graph.SquaredResidual(f);
    if (chi2 >= 0 && chi2 <= f.gate) {
      f.rejected = false;
      Active a;
      a.factor = i;
      a.states = f.states;
      active_.push_back(std::move(a));
      changed = true;
    } else {
      still_rejected.push_back(i);
    }
  }
  rejected_live_ = std::move(still_rejected);
  std::set<int> reject;
  for (int i : fresh_) {
    GraphFactor& f = graph.factor(i);
    const double chi2 = graph.SquaredResidual(f);
    if (chi2 > f.gate || chi2 < 0) reject.insert(i);
  }
  fresh_.clear();
  if (!reject.empty()) {
    std::vector<Active> keep;
    for (auto& a : active_) {
      if (a.factor >= 0 && reject.count(a.factor)) {
        graph.factor(a.factor).rejected = true;
        rejected_live_.push_back(a.factor);
      } else {
        keep.push_back(std::move(a));
      }
    }
    active_ = std::move(keep);
    changed = true;
  }
  return changed;
}

std::vector<LinearTerm> FixedLagSmoother::Terms(Graph& graph, const std::vector<const Active*>& entries) const {
  std::vector<LinearTerm> terms;
  terms.reserve(entries.size());
  for (const Active* a : entries) {
    LinearTerm t;
    if (a->factor >= 0) {
      GraphFactor& f = graph.factor(a->factor);
      t.cost = f.cost.get();
      t.loss = f.loss;
      t.blocks = graph.ParameterBlocks(f);
    } else {
      t.cost = a->prior;
      t.blocks = a->prior->BlockPointers();
    }
    terms.push_back(std::move(t));
  }
  return terms;
}

bool FixedLagSmoother::Held(int body) const {
  return body < static_cast<int>(options_.hold_newest.size()) && options_.hold_newest[body];
}

int FixedLagSmoother::NewestEstimated(int body) const {
  if (body >= static_cast<int>(registered_.size())) return -1;
  const int newest = registered_[body] - 1;
  if (newest >= 0 && held_[body] == newest) return newest - 1 >= first_live_[body] ? newest - 1 : -1;
  return newest;
}

void FixedLagSmoother::HoldNewest(Graph& graph) {
  for (int b = 0; b < graph.NumBodies(); ++b)
    if (Held(b)) held_[b] = registered_[b] - 1;
}

void FixedLagSmoother::CarryHeldForward(Graph& graph) {
  // A held state still has its initial value: a copy of its predecessor made
  // before that one was solved. Left so, each new state would copy an unsolved
  // copy, back to the body's first state: the study's UGV states started every
  // update at the origin, 5 m away, and held there they pulled the UAV's newest
  // estimate through the UWB ranges. Give it its predecessor's solved value.
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const int h = held_[b];
    if (h < 0 || h - 1 < first_live_[b]) continue;
    graph.Set(StateRef{b, h}, graph.Get(StateRef{b, h - 1}));
  }
}

BlockInfo FixedLagSmoother::SolveInfo(double* block) const {
  BlockInfo b = Info(block);
  auto it = owner_.find(block);
  if (it != owner_.end() && held_[it->second.state.body] == it->second.state.index) b.tangent = 0;
  return b;
}

SolveReport FixedLagSmoother::Update(Graph& graph, Time newest, const LeaveFn& on_leave) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  AddNewFactors(graph);
  HoldNewest(graph);
  const auto t1 = Clock::now();
  SolveReport r = SolveWindow(graph);
  const auto t2 = Clock::now();
  for (int round = 0; round < options_.gate_rounds && r.usable; ++round) {
    if (!Gate(graph)) break;
    SolveReport again = SolveWindow(graph);
    again.iterations += r.iterations;
    again.seconds += r.seconds;
    again.initial_cost = r.initial_cost;
    r = again;
  }
  if (r.usable) CarryHeldForward(graph);
  const auto t3 = Clock::now();
  if (options_.covariance) ComputeNewestCovariance(graph);
  const auto t4 = Clock::now();
  if (r.usable) MarginalizeBefore(graph, Cutoff(newest), on_leave);
  const auto t5 = Clock::now();
  auto sec = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  timing_.add += sec(t0, t1);
  timing_.solve += sec(t1, t2);
  timing_.iterations += r.iterations;
  timing_.gate += sec(t2, t3);
  timing_.covariance += sec(t3, t4);
  timing_.marginalize += sec(t4, t5);
  return r;
}

Time FixedLagSmoother::Cutoff(Time newest) const {
  const Time cutoff = newest - FromSeconds(options_.window_s);
  if (options_.min_epochs <= 0) return cutoff;
  const Time floor = newest - FromSeconds(options_.max_window_s);
  const Time reach = static_cast<int>(epochs_.size()) >= options_.min_epochs ? *epochs_.begin() : floor;
  return std::min(cutoff, std::max(reach, floor));
}

void FixedLagSmoother::MarginalizeBefore(Graph& graph, Time cutoff, const LeaveFn& on_leave) {
  // The leaving states, grouped by stamp (a body and its followers), oldest first.
  std::map<Time, std::set<std::pair<int, int>>> by_stamp;
  std::vector<int> new_first = first_live_;
  // (a held state is its body's newest: it never leaves here)
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const auto& st = graph.States(b);
    int i = first_live_[b];
    while (i + 1 < registered_[b] && st[i].stamp < cutoff) {
      by_stamp[st[i].stamp].insert({b, i});
      ++i;
    }
    new_first[b] = i;
  }
  // One group at a time: each Schur complement is then over one group's
  // blocks (15-18 dimensions), and a chain of n states costs n small
  // eliminations instead of one dense one of 15 n (sparse fixes stretch the
  // window by 10 s at a time: 100 states at once). Eliminating in sequence
  // gives the same prior at the same linearisation point.
  for (const auto& [stamp, group] : by_stamp) MarginalizeGroup(graph, group, on_leave);
  first_live_ = new_first;
}

void FixedLagSmoother::MarginalizeGroup(Graph& graph, const std::set<std::pair<int, int>>& leaving,
                                        const LeaveFn& on_leave) {
  std::vector<double*> remove;
  for (const auto& [b, i] : leaving) {
    StateBlocks& blocks = graph.Blocks(StateRef{b, i});
    for (int k = 0; k < StateBlocks::kNumBlocks; ++k) remove.push_back(blocks.Block(k));
  }
  auto touches = [&](const std::vector<StateRef>& states) {
    for (const auto& s : states)
      if (leaving.count({s.body, s.index})) return true;
    return false;
  };
  std::vector<const Active*> involved;
  std::vector<Active> keep;
  // A marginal prior left on variables alone (its states all gone) joins every
  // marginalisation, so that the variables' information stays in one prior
  // instead of one more per group.
  auto variables_only = [](const Active& a) { return a.factor < 0 && a.states.empty(); };
  for (const auto& a : active_)
    if (touches(a.states) || variables_only(a)) involved.push_back(&a);
  MarginalizationResult m = Marginalize(Terms(graph, involved), remove,
                                        [this](double* b) { return Info(b); });
  std::set<const MarginalPrior*> old_priors;
  for (const Active* a : involved) {
    if (a->factor >= 0) {
      GraphFactor& f = graph.factor(a->factor);
      if (on_leave) on_leave(f, graph.SquaredResidual(f), f.cost->num_residuals(), false);
      if (options_.release) f.cost.reset();
    } else {
      old_priors.insert(a->prior);
    }
  }
  for (auto& a : active_)
    if (!touches(a.states) && !variables_only(a)) keep.push_back(std::move(a));
  active_ = std::move(keep);
  std::vector<int> still;
  for (int i : rejected_live_) {
    GraphFactor& f = graph.factor(i);
    if (touches(f.states)) {
      if (on_leave) on_leave(f, graph.SquaredResidual(f), f.cost->num_residuals(), true);
      if (options_.release) f.cost.reset();
    } else {
      still.push_back(i);
    }
  }
  rejected_live_ = std::move(still);
  for (double* b : remove) owner_.erase(b);
  priors_.erase(std::remove_if(priors_.begin(), priors_.end(),
                               [&](const std::unique_ptr<MarginalPrior>& p) { return old_priors.count(p.get()) > 0; }),
                priors_.end());
  if (m.prior) {
    Active a;
    a.prior = m.prior.get();
    for (const auto& bi : m.prior->blocks()) {
      auto o = owner_.find(bi.data);
      if (o == owner_.end()) continue;  // a variable's block: it stays in every window
      if (std::find(a.states.begin(), a.states.end(), o->second.state) == a.states.end()) a.states.push_back(o->second.state);
    }
    active_.push_back(std::move(a));
    priors_.push_back(std::move(m.prior));
  }
  marginalized_states_ += static_cast<long>(leaving.size());
}

void FixedLagSmoother::Finish(Graph& graph, const LeaveFn& on_leave) {
  for (const auto& a : active_)
    if (a.factor >= 0 && on_leave) {
      GraphFactor& f = graph.factor(a.factor);
      on_leave(f, graph.SquaredResidual(f), f.cost->num_residuals(), false);
    }
  for (int i : rejected_live_)
    if (on_leave) {
      GraphFactor& f = graph.factor(i);
      on_leave(f, graph.SquaredResidual(f), f.cost->num_residuals(), true);
    }
}

void FixedLagSmoother::ComputeNewestCovariance(Graph& graph) {
  newest_cov_.resize(0, 0);
  newest_cov_offsets_.clear();
  newest_variable_offsets_.clear();
  cov_error_.clear();
  // Columns: every window state in time order, then the variables and each
  // body's newest state (the trailing block, whose marginal is wanted).
  struct Col {
    Time stamp;
    int body;
    int index;
  };
  std::vector<Col> order, tail;
  newest_cov_offsets_.assign(graph.NumBodies(), -1);
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const auto& st = graph.States(b);
    const int est = NewestEstimated(b);
    for (int i = first_live_[b]; i < registered_[b]; ++i) {
      if (held_[b] == i) continue;  // constant in this update: no columns
      if (i == est) tail.push_back({st[i].stamp, b, i});
      else order.push_back({st[i].stamp, b, i});
    }
  }
  std::sort(order.begin(), order.end(), [](const Col& a, const Col& b) {
    return a.stamp != b.stamp ? a.stamp < b.stamp : a.body < b.body;
  });
  std::unordered_map<const double*, int> column;
  int n = 0;
  auto place = [&](const Col& c) {
    StateBlocks& blocks = graph.Blocks({c.body, c.index});
    for (int k = 0; k < StateBlocks::kNumBlocks; ++k) {
      const BlockInfo bi = Info(blocks.Block(k));
      if (bi.tangent == 0) continue;
      column[blocks.Block(k)] = n;
      n += bi.tangent;
    }
  };
  for (const auto& c : order) place(c);
  const int tail_start = n;
  for (const auto& [data, bi] : variable_blocks_) {  // the variables are in every window
    if (bi.tangent == 0) continue;
    newest_variable_offsets_[data] = n - tail_start;
    column[data] = n;
    n += bi.tangent;
  }
  for (const auto& c : tail) {
    newest_cov_offsets_[c.body] = n - tail_start;
    place(c);
  }
  const int t = n - tail_start;
  if (t == 0) return;
  // Factors on a held state are left out: the held state is a guess, and
  // those factors are (nearly) all its information, so leaving them out is
  // marginalising it.
  std::vector<const Active*> all;
  for (const auto& a : active_) {
    bool on_held = false;
    for (const auto& s : a.states) on_held = on_held || held_[s.body] == s.index;
    if (!on_held) all.push_back(&a);
  }
  std::vector<LinearTerm> terms = Terms(graph, all);
  std::vector<Eigen::Triplet<double>> trip;
  LinearizedTerm lt;
  auto info = [this](double* b) { return Info(b); };
  for (const auto& term : terms) {
    if (!Linearize(term, info, &lt)) continue;
    for (std::size_t a = 0; a < term.blocks.size(); ++a) {
      if (lt.J[a].size() == 0) continue;
      const int ca = column.at(term.blocks[a]);
      for (std::size_t c = 0; c < term.blocks.size(); ++c) {
        if (lt.J[c].size() == 0) continue;
        const int cc = column.at(term.blocks[c]);
        if (cc > ca) continue;  // lower triangle
        const Eigen::MatrixXd blk = lt.J[a].transpose() * lt.J[c];
        for (int i = 0; i < blk.rows(); ++i)
          for (int j = 0; j < blk.cols(); ++j)
            if (ca + i >= cc + j) trip.emplace_back(ca + i, cc + j, blk(i, j));
      }
    }
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(H);
  if (ldlt.info() != Eigen::Success) {
    cov_error_ = "the window's information matrix could not be factorised";
    return;
  }
  const Eigen::VectorXd D = ldlt.vectorD().tail(t);
  if (!(D.array() > 0).all() || !D.allFinite()) {
    cov_error_ = "the window's information is not positive definite (some direction of the newest state or of a "
                 "variable is not observed)";
    return;
  }
  // The trailing block of the unit lower factor (its strict lower part is stored).
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(t, t);
  const auto& Ls = ldlt.matrixL().nestedExpression();
  for (int j = tail_start; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Ls, j); it; ++it)
      if (it.row() > j) L(it.row() - tail_start, j - tail_start) = it.value();
  // Schur complement of the older states: L_TT D_T L_TT^T; its inverse is the marginal.
  Eigen::MatrixXd Linv = L.triangularView<Eigen::UnitLower>().solve(Eigen::MatrixXd::Identity(t, t));
  newest_cov_ = Linv.transpose() * D.cwiseInverse().asDiagonal() * Linv;
}

}  // namespace kestrel
