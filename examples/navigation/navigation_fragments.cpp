#include "navigation_fragments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "navigation_numbers.hpp"

namespace navigation_claims {

const std::vector<std::string> reproduction_blocks{
    "reproduction-tasks",   "reproduction-figure1",     "reproduction-figure3",
    "reproduction-figure4", "reproduction-diagnostics", "reproduction-claims"};
const std::vector<std::string> sensitivity_blocks{"sensitivity-variants", "sensitivity-claims",
                                                  "sensitivity-abstract-states",
                                                  "sensitivity-usage", "sensitivity-criteria"};

namespace {

using Json = nlohmann::json;

double number(const Json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// "mean ± ci95" of a summary estimate.
std::string pm_of(const Json& e, int digits) {
  return fixed(number(e.at("mean")), digits) + " ± " + fixed(number(e.at("ci95")), digits);
}

std::string percent(const Json& share) {
  return share.is_number() ? fixed(100.0 * share.get<double>(), 1) + "%" : "–";
}

// A table cell: a '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& c : cells) out += c.empty() ? " |" : " " + c + " |";
  return out + "\n";
}

std::string rule(std::size_t columns) {
  std::string out = "|";
  for (std::size_t i = 0; i < columns; ++i) out += "---|";
  return out + "\n";
}

std::string block(const std::string& name, const std::string& body) {
  return "<!-- begin generated " + name + " -->\n" + body + "<!-- end generated " + name +
         " -->\n\n";
}

std::string range(double lo, double hi, int digits) {
  return lo == hi ? fixed(lo, digits) : fixed(lo, digits) + "–" + fixed(hi, digits);
}

std::string tasks_block(const Json& s) {
  const Json& tasks = s.at("tasks");
  std::vector<std::string> head{"goal"};
  std::vector<std::string> states{"\\|S\\|"}, actions{"\\|A_ab\\|"}, sigmas{"\\|S_ab\\|"};
  std::vector<std::string> alphas{"abstract actions per σ (mean)"}, v_star{"V*"};
  for (const Json& t : tasks) {
    head.push_back(t.at("goal").get<std::string>());
    states.push_back(std::to_string(t.at("states").get<std::size_t>()));
    actions.push_back(std::to_string(t.at("abstract_actions").get<std::size_t>()));
    sigmas.push_back(std::to_string(t.at("abstract_states").get<std::size_t>()));
    alphas.push_back(fixed(number(t.at("mean_abstract_actions")), 2));
    v_star.push_back(fixed(number(t.at("optimal_value")), 5));
  }
  head.push_back("average");
  for (auto* r : {&states, &actions, &sigmas, &alphas}) r->push_back("");
  v_star.push_back("**" + fixed(number(s.at("optimal_value_average")), 5) + "**");
  return row(head) + rule(head.size()) + row(states) + row(actions) + row(sigmas) + row(alphas) +
         row(v_star);
}

std::string figure1_block(const Json& s) {
  const Json& set = s.at("settings");
  const std::string K = std::to_string(set.at("episodes").get<std::size_t>());
  const std::string early = std::to_string(set.at("early_episodes").get<std::size_t>());
  std::string out = row({"agent", "after episode 1", "mean over episodes 1–" + early,
                         "mean over all", "after episode " + K, "final / V*", "settles"}) +
                    rule(7);
  const std::pair<const char*, const char*> agents[] = {{"concrete", "Concrete (Sarsa(λ))"},
                                                        {"abs_active", "Abs-active"},
                                                        {"abs_passive", "Abs-passive"}};
  for (const auto& [id, name] : agents) {
    const Json& a = s.at("figure1").at(id);
    const Json& settles = a.at("settling_episode_90");
    out += row({name, pm_of(a.at("first"), 4), pm_of(a.at("mean_first_episodes"), 4),
                pm_of(a.at("mean_all_episodes"), 4), pm_of(a.at("final"), 4),
                fixed(number(a.at("final_over_optimal")), 3),
                settles.is_number() ? std::to_string(settles.get<std::size_t>()) : "never"});
  }
  return out;
}

std::string figure3_block(const Json& s) {
  const std::size_t K = s.at("settings").at("episodes").get<std::size_t>();
  const std::size_t very_early = std::min<std::size_t>(very_early_episodes, K);
  const std::string last =
      K > 100 ? std::to_string(K - 99) + "–" + std::to_string(K) : "1–" + std::to_string(K);
  std::string out =
      row({"agent", "episodes 1–" + std::to_string(very_early),
           "1–" + std::to_string(s.at("settings").at("early_episodes").get<int>()),
           "1–" + std::to_string(K), last, "accumulated after " + std::to_string(K)}) +
      rule(6);
  const std::pair<const char*, const char*> agents[] = {
      {"sarsa", "Sarsa(λ)"}, {"s2l", "S2L-RL"}, {"s2l_reuse", "S2L-RL with reuse"}};
  for (const auto& [id, name] : agents) {
    const Json& a = s.at("figure3").at(id);
    out += row({name, pm_of(a.at("mean_very_first_episodes"), 4),
                pm_of(a.at("mean_first_episodes"), 4), pm_of(a.at("mean_all_episodes"), 4),
                pm_of(a.at("mean_last_100"), 4), pm_of(a.at("cumulative_final"), 1)});
  }
  return out;
}

std::string figure4_block(const Json& s) {
  const std::size_t K = s.at("settings").at("episodes").get<std::size_t>();
  const std::string first = "1–" + std::to_string(std::min(usage_split, K));
  const std::string later = K > usage_split
                                ? std::to_string(usage_split + 1) + "–" + std::to_string(K)
                                : "after " + first;
  std::string out =
      row({"agent", "policy", "episodes 1–" + std::to_string(K), first, later, "paper (1–1000)"}) +
      rule(6);
  struct Kind {
    const char* id;
    const char* name;
    const char* paper;
  };
  const Kind kinds[] = {{"concrete", "concrete π_c", "86%"},
                        {"abstract", "abstract π_ab", "4%"},
                        {"past", "past π_past", "10%"}};
  // Each reuse run follows its concrete policy, its abstract one and one per source.
  const std::size_t policies = s.at("behaviour").at("s2l_reuse").at("final_policy_values").size();
  const std::size_t past = policies > 2 ? policies - 2 : 0;
  const std::string past_name =
      "past π_past (" + std::to_string(past) + (past == 1 ? " policy)" : " policies)");
  for (const auto& [agent, name] :
       {std::pair{"s2l_reuse", "S2L-RL with reuse"}, std::pair{"s2l", "S2L-RL"}}) {
    bool first_row = true;
    for (const Kind& k : kinds) {
      const Json& u = s.at("figure4").at(agent).at(k.id);
      const bool reuse = std::string(agent) == "s2l_reuse";
      if (!reuse && std::string(k.id) == "past") continue;  // S2L-RL has no past policies
      const std::string kind = std::string(k.id) == "past" ? past_name : k.name;
      out +=
          row({first_row ? name : "", kind, percent(u.at("all")), percent(u.at("first_episodes")),
               percent(u.at("later_episodes")), reuse ? k.paper : "–"});
      first_row = false;
    }
  }
  return out;
}

std::string diagnostics_block(const Json& s) {
  std::string out = row({"agent", "steps per episode", "goal reached", "grounding fallbacks / step",
                         "final W_j", "runs ending on concrete / abstract / past"}) +
                    rule(6);
  for (const char* id : agent_id) {
    const Json& b = s.at("behaviour").at(id);
    std::string w;
    for (const Json& v : b.at("final_policy_values"))
      w += (w.empty() ? "" : ", ") + fixed(number(v), 3);
    std::string ending = "–";
    if (b.contains("runs_dominated_at_end")) {
      const Json& d = b.at("runs_dominated_at_end");
      ending = percent(d.at("concrete")) + " / " + percent(d.at("abstract")) + " / " +
               percent(d.at("past"));
    }
    out +=
        row({id, fixed(number(b.at("steps_per_episode")), 1), percent(b.at("goal_reached")),
             fixed(number(b.at("grounding_fallbacks_per_step")), 3), w.empty() ? "–" : w, ending});
  }
  const Json& transfer = s.at("transfer");
  if (transfer.empty()) return out;
  double lo_known = 1e300, hi_known = 0, lo_states = 1e300, hi_states = 0, lo_v = 1e300, hi_v = -1,
         sum_v = 0, lo_own = 1e300, hi_own = -1;
  for (const Json& t : transfer) {
    const double known = number(t.at("known_states")),
                 states = number(t.at("target_abstract_states"));
    const double v = number(t.at("past_policy_value")),
                 own = number(t.at("own_abstract_policy_value"));
    lo_known = std::min(lo_known, known), hi_known = std::max(hi_known, known);
    lo_states = std::min(lo_states, states), hi_states = std::max(hi_states, states);
    lo_v = std::min(lo_v, v), hi_v = std::max(hi_v, v), sum_v += v;
    lo_own = std::min(lo_own, own), hi_own = std::max(hi_own, own);
  }
  out += "\nThe past policies know " + range(lo_known, hi_known, 1) + " of a target's " +
         range(lo_states, hi_states, 0) +
         " abstract states (mean over runs); followed greedily on their target their exact values "
         "are " +
         range(lo_v, hi_v, 2) + " (mean " + fixed(sum_v / static_cast<double>(transfer.size()), 2) +
         "), against " + range(lo_own, hi_own, 2) +
         " for the target's own final S2L-RL abstract policy.\n";
  return out;
}

std::string claims_block(const Json& s) {
  std::string out = row({"claim (paper)", "ours", "holds?"}) + rule(3);
  for (const Json& c : s.at("claims")) {
    std::string paper = c.at("paper").get<std::string>();
    if (!paper.empty() && paper[0] >= 'a' && paper[0] <= 'z') paper[0] = char(paper[0] - 'a' + 'A');
    out += row({cell(paper), cell(c.at("evidence").get<std::string>()),
                c.at("holds").get<bool>() ? "yes" : "**no**"});
  }
  return out;
}

const Json& summary_of(const VariantResult& v) {
  return v.analysis->summary;
}

std::vector<std::string> columns_head(const std::string& first,
                                      const std::vector<VariantResult>& variants) {
  std::vector<std::string> head{first};
  for (const VariantResult& v : variants) head.push_back(v.study->variant.column);
  return head;
}

std::string variants_block(const std::vector<VariantResult>& variants) {
  std::string out = row({"variant", "label (folder)", "settings"}) + rule(3);
  for (const VariantResult& v : variants)
    out += row({v.study->variant.column, "`" + v.study->variant.label + "`",
                cell(settings_text(v.study->variant))});
  return out;
}

// Claims (or criteria) x variants: holds / fails with the deciding figures.
std::string side_by_side(const std::vector<VariantResult>& variants, const char* key,
                         const char* yes, const char* no) {
  std::vector<std::string> head =
      columns_head(key == std::string("claims") ? "claim" : "criterion", variants);
  std::string out = row(head) + rule(head.size());
  const Json& first = summary_of(variants.front()).at(key);
  for (std::size_t i = 0; i < first.size(); ++i) {
    std::vector<std::string> cells{"`" + first[i].at("id").get<std::string>() + "`"};
    for (const VariantResult& v : variants) {
      const Json& c = summary_of(v).at(key).at(i);
      cells.push_back(std::string(c.at("holds").get<bool>() ? yes : no) + ": " +
                      cell(c.at("figures").get<std::string>()));
    }
    out += row(cells);
  }
  return out;
}

// Whether each claim holds, one short cell per variant, and how many hold: the overview the
// detailed side-by-side table (figures in every cell) is too wide to give at a glance.
std::string holds_matrix(const std::vector<VariantResult>& variants) {
  std::vector<std::string> head = columns_head("claim", variants);
  std::string out = row(head) + rule(head.size());
  const Json& first = summary_of(variants.front()).at("claims");
  std::vector<std::size_t> held(variants.size(), 0);
  for (std::size_t i = 0; i < first.size(); ++i) {
    std::vector<std::string> cells{"`" + first[i].at("id").get<std::string>() + "`"};
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const bool holds = summary_of(variants[k]).at("claims").at(i).at("holds").get<bool>();
      held[k] += holds;
      cells.push_back(holds ? "holds" : "**fails**");
    }
    out += row(cells);
  }
  std::vector<std::string> total{"claims that hold"};
  for (const std::size_t n : held)
    total.push_back(std::to_string(n) + "/" + std::to_string(first.size()));
  return out + row(total);
}

std::string abstract_states_block(const std::vector<VariantResult>& variants) {
  std::vector<std::string> head{"variant"};
  for (const Json& t : summary_of(variants.front()).at("tasks"))
    head.push_back("goal " + t.at("goal").get<std::string>());
  head.push_back("abstract actions per σ (mean over goals)");
  std::string out = row(head) + rule(head.size());
  for (const VariantResult& v : variants) {
    std::vector<std::string> cells{v.study->variant.column};
    double alphas = 0.0;
    const Json& tasks = summary_of(v).at("tasks");
    // The goals in the first variant's order (group_variants checked they are the same set).
    for (const Json& goal : summary_of(variants.front()).at("tasks"))
      for (const Json& t : tasks)
        if (t.at("goal") == goal.at("goal")) {
          const std::size_t n = t.at("abstract_states").get<std::size_t>();
          const bool inside = n >= paper_abstract_states_min && n <= paper_abstract_states_max;
          cells.push_back(inside ? std::to_string(n) : "**" + std::to_string(n) + "**");
          alphas += number(t.at("mean_abstract_actions"));
        }
    cells.push_back(fixed(alphas / static_cast<double>(tasks.size()), 2));
    out += row(cells);
  }
  return out + "\n\\|S_ab\\| outside the paper's " + std::to_string(paper_abstract_states_min) +
         "–" + std::to_string(paper_abstract_states_max) + " in bold.\n";
}

std::string usage_block(const std::vector<VariantResult>& variants) {
  const std::size_t K =
      summary_of(variants.front()).at("settings").at("episodes").get<std::size_t>();
  std::string out = row({"variant", "concrete", "past", "abstract",
                         "concrete after episode " + std::to_string(usage_split)}) +
                    rule(5);
  for (const VariantResult& v : variants) {
    const Json& u = summary_of(v).at("figure4").at("s2l_reuse");
    out += row({v.study->variant.column, percent(u.at("concrete").at("all")),
                percent(u.at("past").at("all")), percent(u.at("abstract").at("all")),
                percent(u.at("concrete").at("later_episodes"))});
  }
  return out + row({"paper", "86%", "10%", "4%", "–"}) +
         "\nS2L-RL with reuse: share of episodes 1–" + std::to_string(K) +
         " that followed each policy.\n";
}

}  // namespace

std::string reproduction_fragments(const Analysis& analysis) {
  const Json& s = analysis.summary;
  std::string out = block("reproduction-tasks", tasks_block(s)) +
                    block("reproduction-figure1", figure1_block(s)) +
                    block("reproduction-figure3", figure3_block(s)) +
                    block("reproduction-figure4", figure4_block(s)) +
                    block("reproduction-diagnostics", diagnostics_block(s)) +
                    block("reproduction-claims", claims_block(s));
  out.pop_back();  // one newline at the end
  return out;
}

std::string sensitivity_fragments(const std::vector<VariantResult>& variants) {
  std::string out =
      block("sensitivity-variants", variants_block(variants)) +
      block("sensitivity-claims", holds_matrix(variants) + "\nThe figures that decide them:\n\n" +
                                      side_by_side(variants, "claims", "holds", "**fails**")) +
      block("sensitivity-abstract-states", abstract_states_block(variants)) +
      block("sensitivity-usage", usage_block(variants)) +
      block("sensitivity-criteria", side_by_side(variants, "criteria", "yes", "**no**"));
  out.pop_back();
  return out;
}

}  // namespace navigation_claims
