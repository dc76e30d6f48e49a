#include "rmdp/5_applications/transfer/policy_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "message_text.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"

namespace rmdp::transfer {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;
using detail::in_quotes;
using detail::state_where;

// ---------------------------------------------------------------------------------------------
// Writing. A hand-made layout (one action per line) around nlohmann's dump of each scalar, which
// escapes strings and prints doubles in their shortest round-trip form.

/// The top-level key that holds the format version: "version" in version 1, "format_version" since.
const char* version_key(int format_version) {
  return format_version == 1 ? "version" : "format_version";
}

std::string dump(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::strict);
}

void write_record(std::ostream& out, const AbstractPolicyRecord& r) {
  out << "{\n";
  out << "  \"format\": " << dump(policy_file_format) << ",\n";
  // Version 1 named the key "version"; a loaded version-1 record is saved as it was read.
  out << "  \"" << version_key(r.format_version) << "\": " << r.format_version << ",\n";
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

AbstractPolicyRecord read_record(const Json& root, const Reader& in) {
  in.object(root, "the file");
  // Format and version first: a newer version may have any layout, and is reported as such.
  const std::string format = in.string(in.field(root, "format", "the top level"), "\"format\"");
  if (format != policy_file_format)
    in.fail("not an abstract policy file: \"format\" is " + in_quotes(format) + ", expected " +
            in_quotes(policy_file_format));
  // Version 1 named the key "version", later versions "format_version".
  const char* key =
      root.contains("format_version") || !root.contains("version") ? "format_version" : "version";
  const Json& version = in.field(root, key, "the top level");
  if (!version.is_number_integer()) in.fail(in_quotes(key) + " is not an integer");
  if (version.is_number_unsigned()
          ? version.get<std::uint64_t>() > static_cast<std::uint64_t>(policy_file_version)
          : version.get<std::int64_t>() > policy_file_version)
    in.fail("format version " + version.dump() + " is newer than this build reads (up to " +
            std::to_string(policy_file_version) + ")");
  if (version.get<std::int64_t>() < 1)
    in.fail("format version " + version.dump() + " is not a valid version");

  if (version_key(version.get<int>()) != std::string_view(key))
    in.fail("format version " + version.dump() + " names its version \"" +
            version_key(version.get<int>()) + "\", not \"" + key + "\"");

  AbstractPolicyRecord r;
  r.format_version = version.get<int>();
  in.only_fields(root, {"format", key, "domain", "task", "abstraction", "states"}, "the top level");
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

}  // namespace

std::string policy_file_text(const AbstractPolicyRecord& record,
                             const std::filesystem::path& file_for_messages) {
  validate_policy_record(record, file_for_messages);
  try {
    std::ostringstream out;
    write_record(out, record);
    return out.str();
  } catch (const Json::exception& e) {
    throw PolicyFileError(file_for_messages, std::string("cannot encode the record: ") + e.what());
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

}  // namespace rmdp::transfer
