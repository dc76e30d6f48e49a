#include "reference_mdp.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace rmdp::test {

std::size_t ReferenceMdp::dead_ends() const {
  std::size_t n = 0;
  for (std::size_t s = 0; s < keys.size(); ++s) n += !goal[s] && actions[s].empty() ? 1 : 0;
  return n;
}

std::size_t ReferenceMdp::goal_states() const {
  return static_cast<std::size_t>(std::count(goal.begin(), goal.end(), true));
}

std::string six_digits(double x) {
  std::ostringstream out;
  out << std::setprecision(6) << x;
  return out.str();
}

std::string make_state_key(std::vector<std::string> atoms) {
  std::sort(atoms.begin(), atoms.end());
  std::string key;
  for (const auto& a : atoms) {
    if (!key.empty()) key += ' ';
    key += a;
  }
  return key;
}

namespace {

/// Iterates v(s) = backup(s, v) in place (Gauss-Seidel) until the largest change is below
/// `tolerance`; throws when it does not settle.
template <typename Backup>
std::vector<double> iterate(const ReferenceMdp& m, std::vector<double> v, double tolerance,
                            Backup backup) {
  for (int sweep = 0; sweep < 1000000; ++sweep) {
    double change = 0.0;
    for (std::size_t s = 0; s < v.size(); ++s) {
      if (m.goal[s] || m.actions[s].empty()) continue;
      const double next = backup(s, v);
      change = std::max(change, std::abs(next - v[s]));
      v[s] = next;
    }
    if (change < tolerance) return v;
  }
  throw std::runtime_error("reference value iteration did not converge");
}

}  // namespace

std::vector<double> reference_values(const ReferenceMdp& m) {
  return iterate(m, std::vector<double>(m.keys.size(), 0.0), 1e-13,
                 [&](std::size_t s, const std::vector<double>& v) {
                   double best = -1e300;
                   for (const auto& [name, outcomes] : m.actions[s]) {
                     double q = 0.0;
                     for (const ReferenceOutcome& o : outcomes)
                       q += o.probability * (o.reward + m.discount * v[o.next]);
                     best = std::max(best, q);
                   }
                   return best;
                 });
}

std::vector<double> reference_maxprob(const ReferenceMdp& m) {
  std::vector<double> start(m.keys.size(), 0.0);
  for (std::size_t s = 0; s < start.size(); ++s) start[s] = m.goal[s] ? 1.0 : 0.0;
  return iterate(m, std::move(start), 1e-14, [&](std::size_t s, const std::vector<double>& p) {
    double best = 0.0;
    for (const auto& [name, outcomes] : m.actions[s]) {
      double q = 0.0;
      for (const ReferenceOutcome& o : outcomes) q += o.probability * p[o.next];
      best = std::max(best, q);
    }
    return best;
  });
}

double reference_policy_success(const ReferenceMdp& m,
                                const std::function<std::string(const std::string&)>& policy) {
  std::vector<double> start(m.keys.size(), 0.0);
  for (std::size_t s = 0; s < start.size(); ++s) start[s] = m.goal[s] ? 1.0 : 0.0;
  std::vector<const std::vector<ReferenceOutcome>*> chosen(m.keys.size(), nullptr);
  for (std::size_t s = 0; s < m.keys.size(); ++s) {
    const auto it = m.actions[s].find(policy(m.keys[s]));
    if (it != m.actions[s].end()) chosen[s] = &it->second;
  }
  const auto p =
      iterate(m, std::move(start), 1e-14, [&](std::size_t s, const std::vector<double>& v) {
        if (chosen[s] == nullptr) return 0.0;
        double q = 0.0;
        for (const ReferenceOutcome& o : *chosen[s]) q += o.probability * v[o.next];
        return q;
      });
  return p[m.initial];
}

}  // namespace rmdp::test
