#include "small_solve.hpp"

#include <stdexcept>

#include "estimation/batch_smoother.hpp"
#include "graph/graph.hpp"
#include "pipeline/pipeline.hpp"
#include "config/validate.hpp"

namespace kestrel::test {

std::vector<NavState> SolveSmall(const std::vector<NavState>& initial, const std::vector<SmallFactor>& factors) {
  Graph g;
  int body = g.AddBody("b", false);
  for (std::size_t i = 0; i < initial.size(); ++i) g.AddState(body, static_cast<Time>(i), initial[i]);
  for (const auto& f : factors) {
    GraphFactor gf;
    gf.cost = std::make_unique<StateCost>(f.residual, std::vector<StateCost::Slot>(f.states.size()));
    for (int s : f.states) gf.states.push_back({body, s});
    g.AddFactor(std::move(gf));
  }
  DiagnosticSink sink;
  config::Node empty = config::Node::Map({"<test>"});
  Params solver = config::Validate(empty, SolverSchema(), "solver", sink);
  BatchSmoother smoother(solver);
  SolveReport r = smoother.Solve(g);
  if (!r.usable) throw std::runtime_error("solve failed: " + r.message);
  std::vector<NavState> out;
  for (std::size_t i = 0; i < initial.size(); ++i) out.push_back(g.Get({body, static_cast<int>(i)}));
  return out;
}

}  // namespace kestrel::test
