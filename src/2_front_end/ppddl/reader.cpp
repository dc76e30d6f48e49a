// The reader: gives the S-expression tree its PPDDL meaning (the IPPC-2006 fragment), reporting
// "expected ..." at the offending element, and naming what the fragment leaves out.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <string>
#include <system_error>

#include "detail/expressions.hpp"
#include "detail/model.hpp"

namespace rmdp::ppddl::detail {

std::string lower(const std::string& text) {
  std::string out = text;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

namespace {

// Requirements the fragment covers (:fluents and :action-costs for (reward) and (total-cost)
// only, which the reader checks where functions are declared and used).
const std::set<std::string> supported_requirements = {":strips",
                                                      ":typing",
                                                      ":negative-preconditions",
                                                      ":equality",
                                                      ":disjunctive-preconditions",
                                                      ":existential-preconditions",
                                                      ":universal-preconditions",
                                                      ":quantified-preconditions",
                                                      ":conditional-effects",
                                                      ":probabilistic-effects",
                                                      ":rewards",
                                                      ":adl",
                                                      ":fluents",
                                                      ":action-costs"};

const std::set<std::string> unsupported_requirements = {
    ":numeric-fluents",        ":object-fluents",       ":durative-actions",
    ":duration-inequalities",  ":continuous-effects",   ":derived-predicates",
    ":timed-initial-literals", ":preferences",          ":constraints",
    ":non-deterministic",      ":partial-observability"};

class Reader : public ExpressionReader {
 public:
  explicit Reader(const Sources& sources) : ExpressionReader(sources) {}

  void definition(const Node& node, Definitions& out) {
    Cursor c(node, sources_);
    const Node& head = c.next("'define'");
    if (head.is_list || lower(head.text) != "define") fail(head, "expected 'define'");
    const Node& kind = c.next("'(domain NAME)' or '(problem NAME)'");
    const std::string k = kind.is_list && !kind.children.empty() && !kind.children[0].is_list
                              ? lower(kind.children[0].text)
                              : "";
    if (k != "domain" && k != "problem") fail(kind, "expected '(domain NAME)' or '(problem NAME)'");
    Cursor kc(kind, sources_);
    kc.next("");
    const Name name = this->name(kc.next("a name"), "a name");
    kc.finish();
    if (k == "domain") {
      DomainDef d;
      d.name = name;
      d.location = node.location;
      while (!c.done()) domain_item(c.next(""), d);
      out.domains.push_back(std::move(d));
    } else {
      ProblemDef p;
      seen_.clear();
      p.name = name;
      p.location = node.location;
      while (!c.done()) problem_item(c.next(""), p);
      out.problems.push_back(std::move(p));
    }
  }

 private:
  /// The keyword that starts an item `(:kw ...)`, lower case.
  std::string head_keyword(const Node& item, const std::string& what) const {
    if (!item.is_list) fail(item, "expected " + what);
    if (item.children.empty() || item.children[0].is_list) {
      sources_.fail(item.children.empty() ? item.close : item.children[0].location,
                    "expected " + what);
    }
    return lower(item.children[0].text);
  }

  void requirements(Cursor& c) const {
    while (!c.done()) {
      const Node& r = c.next("");
      const std::string key = r.is_list ? "" : lower(r.text);
      if (supported_requirements.contains(key)) continue;
      if (unsupported_requirements.contains(key))
        fail(r, "unsupported requirement '" + r.text + "'");
      fail(r, r.is_list || key.empty() || key[0] != ':' ? "expected a requirement (':strips', ...)"
                                                        : "unknown requirement '" + r.text + "'");
    }
  }

  void action(const Node& item, DomainDef& d) const {
    Cursor c(item, sources_);
    c.next("");
    Action a;
    a.location = item.location;
    a.name = name(c.next("an action name"), "an action name");
    std::set<std::string> seen;
    while (!c.done()) {
      const Node& k = c.next("");
      const std::string key = k.is_list ? "" : lower(k.text);
      if (!key.empty() && !seen.insert(key).second) fail(k, "a second '" + k.text + "'");
      if (key == ":parameters") {
        a.parameters = typed_list_node(c.next("'(' and parameters"), true);
      } else if (key == ":precondition") {
        a.precondition = formula(c.next("a formula"));
      } else if (key == ":effect") {
        a.effect = effect(c.next("an effect"));
      } else {
        fail(k, "expected ':parameters', ':precondition', ':effect' or ')'");
      }
    }
    d.actions.push_back(std::move(a));
  }

  void domain_item(const Node& item, DomainDef& d) const {
    const std::string k =
        head_keyword(item, "a domain item '(:requirements ...)', '(:action ...)', ...");
    Cursor c(item, sources_);
    c.next("");
    if (k == ":requirements") {
      requirements(c);
    } else if (k == ":types") {
      for (Typed& t : typed_list(c, false)) d.types.push_back(std::move(t));
    } else if (k == ":constants") {
      for (Typed& t : typed_list(c, false)) d.constants.push_back(std::move(t));
    } else if (k == ":predicates") {
      while (!c.done()) {
        const Node& p = c.next("");
        if (!p.is_list) fail(p, "expected '(' and a predicate");
        Cursor pc(p, sources_);
        Predicate pred;
        pred.location = p.location;
        pred.name = name(pc.next("a predicate name"), "a predicate name");
        pred.parameters = typed_list(pc, true);
        d.predicates.push_back(std::move(pred));
      }
    } else if (k == ":functions") {
      while (!c.done()) {
        const Node& f = c.next("");
        if (!f.is_list && f.text == "-") {  // `- number` after a function
          const Node& t = c.next("a type");
          if (t.is_list || lower(t.text) != "number") fail(t, "expected 'number'");
          continue;
        }
        if (!f.is_list || f.children.empty()) fail(f, "expected '(' and a function");
        const Name fn = name(f.children[0], "a function name");
        if ((fn.key != "reward" && fn.key != "total-cost") || f.children.size() != 1)
          fail(f.children[0], "unsupported construct: the function '" + fn.spelling +
                                  "' (only (reward) and (total-cost))");
        d.functions.push_back(fn);
      }
    } else if (k == ":action") {
      action(item, d);
    } else if (k == ":derived" || k == ":durative-action" || k == ":constraints" ||
               k == ":timeless" || k == ":axiom") {
      fail(item.children[0], "unsupported construct '" + item.children[0].text + "'");
    } else {
      fail(item.children[0],
           "expected a domain item (':requirements', ':types', ':constants', "
           "':predicates', ':functions', ':action')");
    }
  }

  void metric(Cursor& c, ProblemDef& p, const Node& item) const {
    Metric m;
    m.location = item.location;
    const Node& dir = c.next("'maximize' or 'minimize'");
    const std::string d = dir.is_list ? "" : lower(dir.text);
    if (d != "maximize" && d != "minimize") fail(dir, "expected 'maximize' or 'minimize'");
    m.maximize = d == "maximize";
    const Node& f = c.next("'(reward)' or '(total-cost)'");
    const std::string fk = f.is_list && f.children.size() == 1 && !f.children[0].is_list
                               ? lower(f.children[0].text)
                               : "";
    if (fk != "reward" && fk != "total-cost")
      fail(f, "unsupported construct: a metric other than (reward) or (total-cost)");
    m.total_cost = fk == "total-cost";
    c.finish();
    if (m.maximize == m.total_cost)
      fail(dir, "unsupported construct: the metric '" + dir.text + " (" + f.children[0].text +
                    ")' (only maximize (reward) and minimize (total-cost))");
    p.metric = m;
  }

  void init(Cursor& c, ProblemDef& p) const {
    while (!c.done()) {
      const Node& a = c.next("");
      if (!a.is_list || a.children.empty() || a.children[0].is_list)
        fail(a, "expected an atom '(predicate ...)'");
      const std::string k = lower(a.children[0].text);
      if (k == "=") {  // (= (reward) 0): the value of the reward fluent, which changes nothing
        Cursor ac(a, sources_);
        ac.next("");
        const Node& f = ac.next("'(reward)' or '(total-cost)'");
        const std::string fk = f.is_list && f.children.size() == 1 && !f.children[0].is_list
                                   ? lower(f.children[0].text)
                                   : "";
        if (fk != "reward" && fk != "total-cost")
          fail(f,
               "unsupported construct: a numeric fluent in (:init) other than (reward) and "
               "(total-cost)");
        number(ac.next("a number"), "a number");
        ac.finish();
        continue;
      }
      if (k == "not")
        fail(a.children[0],
             "unsupported construct: a negative initial atom "
             "(atoms not listed are false)");
      if (k == "probabilistic" || k == "and" || k == "oneof")
        fail(a.children[0], "unsupported construct: '" + a.children[0].text +
                                "' in (:init) (the initial state is the listed atoms)");
      p.init.push_back(atom(a));
    }
  }

  void problem_item(const Node& item, ProblemDef& p) {
    const std::string k = head_keyword(item, "a problem item '(:domain ...)', '(:init ...)', ...");
    if (k != ":requirements" && k != ":objects" && k != ":init" && !seen_.insert(k).second)
      fail(item.children[0], "a second '(" + item.children[0].text + " ...)'");
    Cursor c(item, sources_);
    c.next("");
    if (k == ":domain") {
      p.domain = name(c.next("a domain name"), "a domain name");
      c.finish();
    } else if (k == ":requirements") {
      requirements(c);
    } else if (k == ":objects") {
      for (Typed& t : typed_list(c, false)) p.objects.push_back(std::move(t));
    } else if (k == ":init") {
      init(c, p);
    } else if (k == ":goal") {
      p.goal = formula(c.next("a formula"));
      c.finish();
    } else if (k == ":goal-reward") {
      p.goal_reward = number(c.next("a number"), "a number");
      p.goal_reward_location = item.location;
      c.finish();
    } else if (k == ":metric") {
      metric(c, p, item);
    } else if (k == ":constraints" || k == ":length") {
      fail(item.children[0], "unsupported construct '" + item.children[0].text + "'");
    } else {
      fail(item.children[0],
           "expected a problem item (':domain', ':requirements', ':objects', "
           "':init', ':goal', ':goal-reward', ':metric')");
    }
  }

  std::set<std::string> seen_;  ///< the items of the problem being read
};

}  // namespace

void read(const std::vector<Node>& nodes, const Sources& sources, Definitions& out) {
  Reader reader(sources);
  for (const Node& node : nodes) reader.definition(node, out);
}

}  // namespace rmdp::ppddl::detail
