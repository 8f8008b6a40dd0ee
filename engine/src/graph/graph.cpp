#include "graph/graph.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace kestrel {

int Graph::AddBody(const std::string& name, bool position_only) {
  Body b;
  b.name = name;
  b.position_only = position_only;
  bodies_.push_back(std::move(b));
  return static_cast<int>(bodies_.size()) - 1;
}

StateRef Graph::AddState(int body, Time stamp, const NavState& guess) {
  Body& b = bodies_.at(body);
  StateBlocks blocks;
  blocks.stamp = stamp;
  blocks.Set(guess);
  b.blocks.push_back(blocks);
  if (b.states.size() == 0) b.first_stamp = stamp;
  StateRef ref{body, static_cast<int>(b.states.size())};
  b.states.push_back({ref, stamp});
  return ref;
}

int Graph::AddVariable(VariableInfo info, const std::vector<double>& initial) {
  GraphVariable v;
  info.id = static_cast<int>(variables_.size());
  v.ambient = info.kind == VariableKind::kRotation ? 4 : info.dim;
  if (static_cast<int>(initial.size()) != v.ambient || v.ambient > static_cast<int>(v.value.size()))
    throw std::invalid_argument("variable '" + info.name + "': " + std::to_string(initial.size()) +
                                " initial values for " + std::to_string(v.ambient));
  std::copy(initial.begin(), initial.end(), v.value.begin());
  v.initial = initial;
  v.info = std::move(info);
  variables_.push_back(std::move(v));
  return variables_.back().info.id;
}

StateBlocks& Graph::BlocksOf(Body& b, const StateRef& s) {
  if (s.index < 0 || static_cast<std::size_t>(s.index) < b.states.first())
    throw std::out_of_range("state " + std::to_string(s.index) + " of body '" + b.name + "' has left the graph");
  return b.blocks.at(static_cast<std::size_t>(s.index) - b.states.first());
}

void Graph::RetireStates(int body, std::size_t end) {
  Body& b = bodies_.at(body);
  while (b.states.first() < end && !b.states.empty()) {
    b.states.pop_front();
    b.blocks.pop_front();
  }
}

void Graph::RetireFactors(std::size_t end) {
  while (!factors_.empty() && first_factor_ < end) {
    GraphFactor& f = factors_.front();
    if (f.cost && !f.states.empty()) break;  // still in use
    if (f.cost) standing_.emplace(first_factor_, std::move(f));
    factors_.pop_front();
    ++first_factor_;
  }
}

long Graph::TangentDimension() const {
  long n = 0;
  for (const auto& b : bodies_) n += static_cast<long>(b.states.size()) * (b.position_only ? 3 : NavState::kTangentDim);
  for (const auto& v : variables_)
    if (!v.info.fixed) n += v.info.dim;
  return n;
}

int Graph::StateAtOrBefore(int body, Time t) const {
  const Body& b = bodies_.at(body);
  const StateList& s = b.states;
  if (s.size() == 0 || t < b.first_stamp) return -1;
  auto it = std::upper_bound(s.begin(), s.end(), t,
                             [](Time v, const StateInfo& i) { return v < i.stamp; });
  // Before the oldest state still here: the last retired one (if any) is at or before t.
  return static_cast<int>(s.first() + (it - s.begin())) - 1;
}

std::vector<double*> Graph::ParameterBlocks(const GraphFactor& f) {
  std::vector<double*> blocks;
  blocks.reserve(f.states.size() * StateBlocks::kNumBlocks + f.variables.size());
  for (const auto& s : f.states) {
    StateBlocks& b = Blocks(s);
    for (int k = 0; k < StateBlocks::kNumBlocks; ++k) blocks.push_back(b.Block(k));
  }
  for (int id : f.variables) blocks.push_back(variable(id).value.data());
  return blocks;
}

double Graph::SquaredResidual(const GraphFactor& f) {
  if (!f.cost) return -1.0;
  std::vector<double*> blocks = ParameterBlocks(f);
  std::vector<double> r(f.cost->num_residuals());
  if (!f.cost->Evaluate(blocks.data(), r.data(), nullptr)) return -1.0;
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

}  // namespace kestrel
