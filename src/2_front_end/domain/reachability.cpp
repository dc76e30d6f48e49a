#include "rmdp/2_front_end/domain/reachability.hpp"

#include <algorithm>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>

namespace rmdp::domain {

ReachabilityReport analyse_reachability(const model::TabularRmdp& model) {
  // The reversed state graph: an edge s' -> s for every transition s -> s'.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  const std::size_t n = model.num_states();
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (StateId s = 0; s < n; ++s) {
    if (model.is_terminal(s)) continue;  // absorbing: nothing leaves a goal or terminal state
    for (std::size_t p = model.pair_begin(s);
         p < model.pair_begin(s) + model.allowed_actions(s).size(); ++p)
      for (const model::Outcome& o : model.outcomes(p))
        if (o.state != s) edges.emplace_back(o.state, s);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Graph reversed(edges.begin(), edges.end(), n);

  ReachabilityReport report;
  report.states = n;
  report.edges = edges.size();
  std::vector<boost::default_color_type> colour(n, boost::white_color);
  auto colours =
      boost::make_iterator_property_map(colour.begin(), boost::get(boost::vertex_index, reversed));
  for (StateId s = 0; s < n; ++s) {
    report.terminal_states += model.is_terminal(s) && !model.is_goal(s);
    if (!model.is_goal(s)) continue;
    ++report.goal_states;
    if (colour[s] == boost::white_color)
      boost::breadth_first_visit(reversed, s,
                                 boost::visitor(boost::default_bfs_visitor()).color_map(colours));
  }
  for (StateId s = 0; s < n; ++s) {
    if (colour[s] != boost::white_color)
      ++report.reach_goal;
    else
      report.dead_ends.push_back(s);
  }
  const auto b0 = model.initial_distribution();
  for (StateId s = 0; s < b0.size() && s < n; ++s) {
    if (b0[s] <= 0.0) continue;
    ++report.initial_states;
    if (colour[s] != boost::white_color) ++report.initial_reach_goal;
  }
  return report;
}

}  // namespace rmdp::domain
