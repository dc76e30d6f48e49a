#include "rmdp/5_applications/transfer/policy_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"

namespace rmdp::transfer {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

std::string in_quotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

std::string join_quoted(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + in_quotes(items[i]);
  return out + "]";
}

// ---------------------------------------------------------------------------------------------
// The greedy set. Exact equality, as learn::sample_argmax breaks ties: the file's greedy set is
// then exactly the set the learner's greedy policy would draw from on the source task, and a
// reload (bit-exact values) recomputes the same set.

std::vector<std::string> argmax_set(const std::vector<ActionValue>& actions) {
  std::vector<std::string> out;
  if (actions.empty()) return out;
  double best = actions.front().q;
  for (const ActionValue& a : actions) best = std::max(best, a.q);
  for (const ActionValue& a : actions)
    if (a.q == best) out.push_back(a.action);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Settings: those that define S_ab and the printed names must match between file and target.

/// The settings as compared: type and predicate lists as sorted sets (their order means nothing).
struct ComparedSettings {
  std::optional<std::vector<std::string>> abstracted_types;
  std::vector<std::string> left_out_predicates;
  abstraction::Semantics semantics;
  friend bool operator==(const ComparedSettings&, const ComparedSettings&) = default;
};

std::vector<std::string> sorted_set(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

ComparedSettings compared(const abstraction::AbstractionSettings& s) {
  ComparedSettings c{std::nullopt, sorted_set(s.left_out_predicates), s.semantics};
  if (s.abstracted_types) c.abstracted_types = sorted_set(*s.abstracted_types);
  return c;
}

std::string describe(const ComparedSettings& c) {
  return std::string("abstracted types ") +
         (c.abstracted_types ? join_quoted(*c.abstracted_types) : "all") +
         ", left-out predicates " + join_quoted(c.left_out_predicates) + ", semantics " +
         abstraction::to_string(c.semantics);
}

// ---------------------------------------------------------------------------------------------
// Writing. A hand-made layout (one action per line) around nlohmann's dump of each scalar, which
// escapes strings and prints doubles in their shortest round-trip form.

std::string dump(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::strict);
}

void write_record(std::ostream& out, const AbstractPolicyRecord& r) {
  out << "{\n";
  out << "  \"format\": " << dump(policy_file_format) << ",\n";
  out << "  \"version\": " << r.format_version << ",\n";
  out << "  \"domain\": " << dump(r.domain) << ",\n";
  out << "  \"task\": {";
  for (std::size_t i = 0; i < r.task.size(); ++i)
    out << (i ? ", " : "") << dump(r.task[i].first) << ": " << dump(r.task[i].second);
  out << "},\n";
  const abstraction::AbstractionSettings& s = r.settings;
  out << "  \"abstraction\": {\n";
  out << "    \"abstracted_types\": " << (s.abstracted_types ? dump(*s.abstracted_types) : "null")
      << ",\n";
  out << "    \"left_out_predicates\": " << dump(s.left_out_predicates) << ",\n";
  out << "    \"semantics\": " << dump(abstraction::to_string(s.semantics)) << ",\n";
  out << "    \"substitution\": " << dump(abstraction::to_string(s.substitution)) << "\n";
  out << "  },\n";
  out << "  \"states\": [";
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    const StateEntry& e = r.states[i];
    out << (i ? ",\n" : "\n") << "    {\n";
    out << "      \"state\": " << dump(e.state) << ",\n";
    out << "      \"actions\": [";
    for (std::size_t k = 0; k < e.actions.size(); ++k)
      out << (k ? ",\n" : "\n") << "        {\"action\": " << dump(e.actions[k].action)
          << ", \"q\": " << dump(e.actions[k].q) << "}";
    out << (e.actions.empty() ? "],\n" : "\n      ],\n");
    out << "      \"greedy\": " << dump(e.greedy) << "\n";
    out << "    }";
  }
  out << (r.states.empty() ? "]\n" : "\n  ]\n");
  out << "}\n";
}

// ---------------------------------------------------------------------------------------------
// Reading: strict. Every field is required, no other field is allowed (a new field means a new
// version), every type is checked, and the first problem found is the error.

class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const { throw PolicyFileError(file_, reason); }

  const Json& field(const Json& object, const char* key, const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) fail("missing field \"" + std::string(key) + "\" in " + where);
    return *it;
  }
  void only_fields(const Json& object, std::initializer_list<const char*> keys,
                   const std::string& where) const {
    for (auto it = object.begin(); it != object.end(); ++it)
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return it.key() == k; }))
        fail("unknown field \"" + it.key() + "\" in " + where);
  }
  const Json& object(const Json& j, const std::string& what) const {
    if (!j.is_object()) fail(what + " is not an object");
    return j;
  }
  const Json& array(const Json& j, const std::string& what) const {
    if (!j.is_array()) fail(what + " is not an array");
    return j;
  }
  std::string string(const Json& j, const std::string& what) const {
    if (!j.is_string()) fail(what + " is not a string");
    return j.get<std::string>();
  }
  std::vector<std::string> strings(const Json& j, const std::string& what) const {
    array(j, what);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.size(); ++i)
      out.push_back(string(j[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }
  double number(const Json& j, const std::string& what) const {
    if (!j.is_number()) fail(what + " is not a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(what + " is not finite");
    return v;
  }

 private:
  const fs::path& file_;
};

std::string state_where(std::size_t i) {
  return "states[" + std::to_string(i) + "]";
}

AbstractPolicyRecord read_record(const Json& root, const Reader& in) {
  in.object(root, "the file");
  // Format and version first: a newer version may have any layout, and is reported as such.
  const std::string format = in.string(in.field(root, "format", "the top level"), "\"format\"");
  if (format != policy_file_format)
    in.fail("not an abstract policy file: \"format\" is " + in_quotes(format) + ", expected " +
            in_quotes(policy_file_format));
  const Json& version = in.field(root, "version", "the top level");
  if (!version.is_number_integer()) in.fail("\"version\" is not an integer");
  if (version.is_number_unsigned()
          ? version.get<std::uint64_t>() > static_cast<std::uint64_t>(policy_file_version)
          : version.get<std::int64_t>() > policy_file_version)
    in.fail("format version " + version.dump() + " is newer than this build reads (up to " +
            std::to_string(policy_file_version) + ")");
  if (version.get<std::int64_t>() < 1)
    in.fail("format version " + version.dump() + " is not a valid version");

  AbstractPolicyRecord r;
  r.format_version = version.get<int>();
  in.only_fields(root, {"format", "version", "domain", "task", "abstraction", "states"},
                 "the top level");
  r.domain = in.string(in.field(root, "domain", "the top level"), "\"domain\"");

  const Json& task = in.object(in.field(root, "task", "the top level"), "\"task\"");
  for (auto it = task.begin(); it != task.end(); ++it)
    r.task.emplace_back(it.key(), in.string(it.value(), "task parameter " + in_quotes(it.key())));

  const Json& abs = in.object(in.field(root, "abstraction", "the top level"), "\"abstraction\"");
  in.only_fields(abs, {"abstracted_types", "left_out_predicates", "semantics", "substitution"},
                 "\"abstraction\"");
  const Json& types = in.field(abs, "abstracted_types", "\"abstraction\"");
  if (!types.is_null()) r.settings.abstracted_types = in.strings(types, "\"abstracted_types\"");
  r.settings.left_out_predicates = in.strings(
      in.field(abs, "left_out_predicates", "\"abstraction\""), "\"left_out_predicates\"");
  const std::string semantics =
      in.string(in.field(abs, "semantics", "\"abstraction\""), "\"semantics\"");
  const auto semantics_value = abstraction::semantics_from_name(semantics);
  if (!semantics_value)
    in.fail("in \"abstraction\": unknown semantics '" + semantics +
            "' (expected 'variant' or 'core')");
  r.settings.semantics = *semantics_value;
  const std::string substitution =
      in.string(in.field(abs, "substitution", "\"abstraction\""), "\"substitution\"");
  const auto substitution_value = abstraction::substitution_from_name(substitution);
  if (!substitution_value)
    in.fail("in \"abstraction\": unknown substitution '" + substitution +
            "' (expected 'plain' or 'injective')");
  r.settings.substitution = *substitution_value;

  const Json& states = in.array(in.field(root, "states", "the top level"), "\"states\"");
  r.states.reserve(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string where = state_where(i);
    const Json& s = in.object(states[i], where);
    in.only_fields(s, {"state", "actions", "greedy"}, where);
    StateEntry e;
    e.state = in.string(in.field(s, "state", where), where + ".state");
    const Json& actions = in.array(in.field(s, "actions", where), where + ".actions");
    for (std::size_t k = 0; k < actions.size(); ++k) {
      const std::string aw = where + ".actions[" + std::to_string(k) + "]";
      const Json& a = in.object(actions[k], aw);
      in.only_fields(a, {"action", "q"}, aw);
      ActionValue v;
      v.action = in.string(in.field(a, "action", aw), aw + ".action");
      v.q = in.number(in.field(a, "q", aw), aw + ".q (state " + in_quotes(e.state) + ", action " +
                                                in_quotes(v.action) + ")");
      e.actions.push_back(std::move(v));
    }
    e.greedy = in.strings(in.field(s, "greedy", where), where + ".greedy");
    r.states.push_back(std::move(e));
  }
  return r;
}

/// nlohmann's message without its "[json.exception.parse_error.101] " tag and its own position.
std::string json_detail(const std::string& what) {
  std::string detail = what;
  if (detail.starts_with("[json.exception.")) {
    const std::size_t end = detail.find("] ");
    if (end != std::string::npos) detail.erase(0, end + 2);
  }
  if (detail.starts_with("parse error")) {
    const std::size_t colon = detail.find(": ");
    if (colon != std::string::npos) detail.erase(0, colon + 2);
  }
  return detail;
}

/// "line L, column C" of the 1-based byte offset nlohmann reports.
std::string position_of(const std::string& text, std::size_t byte) {
  const std::size_t end = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n')
      ++line, column = 1;
    else
      ++column;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann keeps the last of duplicate keys silently; a duplicate is a corrupted (or badly merged)
// file, so the parser callback rejects it.
Json parse_strict(const std::string& text, const fs::path& file) {
  std::vector<std::unordered_set<std::string>> open_objects;
  const Json::parser_callback_t check = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        open_objects.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        open_objects.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!open_objects.back().insert(parsed.get<std::string>()).second)
          throw PolicyFileError(
              file, "duplicate key " + in_quotes(parsed.get<std::string>()) + " in one object");
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const Json::parse_error& e) {
    throw PolicyFileError(
        file, position_of(text, e.byte) +
                  ": not valid JSON (truncated or corrupted?): " + json_detail(e.what()));
  } catch (const Json::out_of_range& e) {
    throw PolicyFileError(file, std::string("a number out of range: ") + json_detail(e.what()));
  }
}

// ---------------------------------------------------------------------------------------------
// Binding: names of the file that the target does not have must still be names over the target's
// vocabulary, in the canonical printed form the abstraction uses. A name the target has is valid
// by construction (it is the target's own), so only the others are parsed.

void check_foreign_state(const std::string& name, const model::Vocabulary& vocabulary,
                         const Reader& in) {
  std::string canonical;
  try {
    canonical =
        abstraction::to_string(abstraction::canonical_form(
                                   abstraction::parse_abstract_state(name, vocabulary), vocabulary),
                               vocabulary);
  } catch (const abstraction::AbstractionError& e) {
    in.fail("state " + in_quotes(name) + " does not fit the target task: " + e.what());
  }
  if (canonical != name)
    in.fail("state " + in_quotes(name) + " is not in canonical form (the abstraction prints it " +
            in_quotes(canonical) + ")");
}

void check_foreign_action(const std::string& name, const model::Vocabulary& vocabulary,
                          const Reader& in) {
  std::string canonical;
  try {
    canonical =
        abstraction::to_string(abstraction::parse_abstract_action(name, vocabulary), vocabulary);
  } catch (const abstraction::AbstractionError& e) {
    in.fail("action " + in_quotes(name) + " does not fit the target task: " + e.what());
  }
  if (canonical != name)
    in.fail("action " + in_quotes(name) + " is not in canonical form (the abstraction prints it " +
            in_quotes(canonical) + ")");
}

std::string make_label(const fs::path& source,
                       const std::vector<std::pair<std::string, std::string>>& task) {
  std::string label = source.filename().string();
  if (task.empty()) return label;
  label += " (";
  for (std::size_t i = 0; i < task.size(); ++i)
    label += (i ? ", " : "") + task[i].first + "=" + task[i].second;
  return label + ")";
}

}  // namespace

PolicyFileError::PolicyFileError(std::filesystem::path file, std::string reason)
    : Error("policy file \"" + file.string() + "\": " + reason),
      file_(std::move(file)),
      reason_(std::move(reason)) {}

AbstractPolicyRecord make_policy_record(const abstraction::Abstraction& abstraction,
                                        const learn::QFunction& q_ab, std::string domain,
                                        std::vector<std::pair<std::string, std::string>> task) {
  if (q_ab.num_states() != abstraction.num_abstract_states() ||
      q_ab.num_actions() != abstraction.num_abstract_actions())
    throw std::invalid_argument(
        "make_policy_record: Q_ab is " + std::to_string(q_ab.num_states()) + " x " +
        std::to_string(q_ab.num_actions()) + ", the abstraction has " +
        std::to_string(abstraction.num_abstract_states()) + " abstract states and " +
        std::to_string(abstraction.num_abstract_actions()) + " abstract actions");
  // Linked abstract actions are named relative to their sigma's variables: format 1 keys actions by
  // name alone and cannot tell goToDoor(Y) of one sigma from goToDoor(Y) of another.
  if (abstraction.linked())
    throw std::invalid_argument(
        "make_policy_record: policy files (format version 1) hold fresh-variable abstract actions "
        "only, not linked ones");
  AbstractPolicyRecord r;
  r.domain = std::move(domain);
  r.task = std::move(task);
  r.settings = abstraction.settings();
  r.states.reserve(abstraction.num_abstract_states());
  for (abstraction::AbstractStateId sigma = 0; sigma < abstraction.num_abstract_states(); ++sigma) {
    StateEntry e;
    e.state = abstraction.state_name(sigma);
    for (const abstraction::AbstractActionId alpha : abstraction.abstract_actions(sigma))
      e.actions.push_back({abstraction.action_name(alpha), q_ab(sigma, alpha)});
    e.greedy = argmax_set(e.actions);
    r.states.push_back(std::move(e));
  }
  return r;
}

void validate_policy_record(const AbstractPolicyRecord& r, const std::filesystem::path& file) {
  const Reader in(file);
  if (r.format_version < 1 || r.format_version > policy_file_version)
    in.fail("format version " + std::to_string(r.format_version) +
            " is not supported (this build reads 1 to " + std::to_string(policy_file_version) +
            ")");
  if (r.domain.empty()) in.fail("the domain name is empty");
  std::set<std::string_view> parameters;
  for (const auto& [name, value] : r.task)
    if (name.empty() || !parameters.insert(name).second)
      in.fail("task parameter " + in_quotes(name) + " is empty or given twice");
  std::unordered_set<std::string_view> states;
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    const StateEntry& e = r.states[i];
    const std::string where = state_where(i) + " (state " + in_quotes(e.state) + ")";
    if (e.state.empty()) in.fail(state_where(i) + " has an empty state name");
    if (!states.insert(e.state).second)
      in.fail("duplicate state " + in_quotes(e.state) + " at " + state_where(i));
    std::unordered_set<std::string_view> actions;
    for (const ActionValue& a : e.actions) {
      if (a.action.empty()) in.fail(where + " has an action with an empty name");
      if (!actions.insert(a.action).second)
        in.fail(where + " lists action " + in_quotes(a.action) + " twice");
      if (!std::isfinite(a.q))
        in.fail(where + ": the q of action " + in_quotes(a.action) + " is not finite");
    }
    std::set<std::string> greedy;
    for (const std::string& g : e.greedy) {
      if (!actions.contains(g))
        in.fail(where + ": greedy action " + in_quotes(g) + " is not among its actions");
      if (!greedy.insert(g).second)
        in.fail(where + ": greedy action " + in_quotes(g) + " is given twice");
    }
    const std::vector<std::string> expected = argmax_set(e.actions);
    if (greedy != std::set<std::string>(expected.begin(), expected.end()))
      in.fail(where + ": the greedy set " + join_quoted(e.greedy) +
              " is not the set of its actions with the maximal q, " + join_quoted(expected));
  }
}

void save_policy_file(const AbstractPolicyRecord& record, const std::filesystem::path& file) {
  validate_policy_record(record, file);
  try {
    write_file_atomically(file, [&](std::ostream& out) { write_record(out, record); });
  } catch (const Json::exception& e) {
    throw PolicyFileError(file, std::string("cannot encode the record: ") + e.what());
  } catch (const PolicyFileError&) {
    throw;
  } catch (const Error& e) {
    // write_file_atomically names the file and the reason; rethrown as the one type callers catch.
    throw PolicyFileError(file, e.what());
  }
}

AbstractPolicyRecord load_policy_file(const std::filesystem::path& file) {
  const Reader in(file);
  // A FIFO or a device would block or never end; a policy file is a regular file.
  std::error_code kind_error;
  const fs::file_status status = fs::status(file, kind_error);
  if (!kind_error && fs::exists(status) && !fs::is_regular_file(status))
    in.fail("is not a regular file");
  std::ifstream stream(file, std::ios::binary);
  if (!stream) in.fail("cannot be opened for reading");
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) in.fail("cannot be read");
  const std::string contents = std::move(text).str();
  if (contents.empty()) in.fail("is empty");
  AbstractPolicyRecord r = read_record(parse_strict(contents, file), in);
  validate_policy_record(r, file);
  return r;
}

PastPolicy::PastPolicy(std::string label,
                       const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
                       std::size_t num_abstract_actions)
    : label_(std::move(label)) {
  offset_.assign(1, 0);
  for (const auto& actions : greedy) {
    const std::size_t begin = action_.size();
    for (const abstraction::AbstractActionId alpha : actions) {
      if (alpha >= num_abstract_actions)
        throw std::invalid_argument("PastPolicy " + label_ + ": abstract action id " +
                                    std::to_string(alpha) + " out of range (the task has " +
                                    std::to_string(num_abstract_actions) + ")");
      action_.push_back(alpha);
    }
    std::sort(action_.begin() + static_cast<std::ptrdiff_t>(begin), action_.end());
    offset_.push_back(action_.size());
    if (action_.size() > begin) ++statistics_.known_states;
  }
  statistics_.file_states = statistics_.matched_states = greedy.size();
  statistics_.absent_states = greedy.size() - statistics_.known_states;
}

PastPolicy PastPolicy::bind(const AbstractPolicyRecord& record,
                            const abstraction::Abstraction& target, std::string_view target_domain,
                            const std::filesystem::path& source) {
  const Reader in(source);
  validate_policy_record(record, source);
  if (target.linked())
    in.fail(
        "the target task uses linked abstract actions (--action-variables linked); policy files of "
        "format "
        "version 1 hold fresh-variable abstract actions only");
  if (record.domain != target_domain)
    in.fail("written for domain " + in_quotes(record.domain) + ", the target task is of domain " +
            in_quotes(target_domain));
  const ComparedSettings file_settings = compared(record.settings),
                         target_settings = compared(target.settings());
  if (file_settings != target_settings)
    in.fail("written with other abstraction settings (" + describe(file_settings) +
            ") than the target's (" + describe(target_settings) + ")");

  const model::Vocabulary& vocabulary = target.vocabulary();
  const std::size_t n = target.num_abstract_states();
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::vector<std::size_t> entry_of(n, none);
  // alpha name -> target id (nullopt: valid over the vocabulary, but not an abstract action of the
  // target). Few distinct names: each is looked up (and, if foreign, parsed) once.
  std::unordered_map<std::string_view, std::optional<abstraction::AbstractActionId>> alpha_of;

  PastPolicy p;
  p.statistics_.file_states = record.states.size();
  for (std::size_t i = 0; i < record.states.size(); ++i) {
    const StateEntry& e = record.states[i];
    const std::optional<abstraction::AbstractStateId> sigma = target.find_state(e.state);
    if (sigma) {
      entry_of[*sigma] = i;
      ++p.statistics_.matched_states;
    } else {
      check_foreign_state(e.state, vocabulary, in);
    }
    for (const ActionValue& a : e.actions) {
      if (alpha_of.contains(a.action)) continue;
      const std::optional<abstraction::AbstractActionId> alpha = target.find_action(a.action);
      if (!alpha) check_foreign_action(a.action, vocabulary, in);
      alpha_of.emplace(a.action, alpha);
    }
  }

  p.offset_.assign(n + 1, 0);
  for (std::size_t sigma = 0; sigma < n; ++sigma) {
    const std::size_t begin = p.action_.size();
    if (entry_of[sigma] != none)
      for (const std::string& g : record.states[entry_of[sigma]].greedy) {
        if (const std::optional<abstraction::AbstractActionId> alpha = alpha_of.at(g))
          p.action_.push_back(*alpha);
        else
          ++p.statistics_.dropped_actions;
      }
    std::sort(p.action_.begin() + static_cast<std::ptrdiff_t>(begin), p.action_.end());
    p.offset_[sigma + 1] = p.action_.size();
    if (p.action_.size() > begin) ++p.statistics_.known_states;
  }
  p.statistics_.absent_states = n - p.statistics_.known_states;
  p.label_ = make_label(source, record.task);
  p.source_task_ = record.task;
  return p;
}

PastPolicy PastPolicy::load(const std::filesystem::path& file,
                            const abstraction::Abstraction& target,
                            std::string_view target_domain) {
  return bind(load_policy_file(file), target, target_domain, file);
}

std::vector<PastPolicy> load_past_policies(std::span<const std::filesystem::path> files,
                                           const abstraction::Abstraction& target,
                                           std::string_view target_domain) {
  std::vector<PastPolicy> out;
  out.reserve(files.size());
  for (const std::filesystem::path& f : files)
    out.push_back(PastPolicy::load(f, target, target_domain));
  return out;
}

}  // namespace rmdp::transfer
