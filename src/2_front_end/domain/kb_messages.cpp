#include "kb_messages.hpp"

#include <regex>
#include <utility>

namespace rmdp::domain {

namespace {

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

}  // namespace

void KbMessages::name(std::string predicate, std::string construct, SourceLocation location) {
  names_.push_back({std::move(predicate), std::move(construct), std::move(location)});
}

void KbMessages::text(std::size_t prefix, SourceLocation start) {
  texts_.push_back({prefix, std::move(start)});
}

std::string KbMessages::translate(const std::string& message) const {
  std::string out = message;
  for (const Name& n : names_) {
    // As the engine quotes them: `'$rmdp_x'(A, B)` for a query, predicate '$rmdp_x'/2 for a
    // running predicate, "clause for '$rmdp_x'/2" for a sandbox refusal, or the bare name.
    const std::string quoted = "'" + n.predicate + "'";
    const std::regex pattern("(`" + std::regex_replace(quoted, std::regex(R"([$])"), R"(\$&)") +
                             R"((\([^()`]*\))?`)|((predicate|clause of|clause for) )?)" +
                             std::regex_replace(quoted, std::regex(R"([$])"), R"(\$&)") +
                             R"((\([^()]*\))?(/[0-9]+)?)");
    out = std::regex_replace(out, pattern, n.construct);
  }
  replace_all(out, module_ + ":", "");
  replace_all(out, " in " + module_, " in the knowledge base");
  replace_all(out, module_, "the knowledge base");
  return out;
}

kb::Diagnostic KbMessages::translate(kb::Diagnostic d, const std::string& context) const {
  // A place in a generated clause's head, or a column of its first line, belongs to the user's
  // text: the head was written before the user's first byte.
  if (d.where.line > 0 && d.where.column > 0) {
    for (const Text& t : texts_) {
      if (t.start.file != d.where.file || t.start.line != static_cast<std::size_t>(d.where.line))
        continue;
      const auto column = static_cast<std::size_t>(d.where.column);
      d.where.column = static_cast<int>(column > t.prefix ? t.start.column + (column - 1 - t.prefix)
                                                          : t.start.column);
      break;
    }
  }
  // A message about a generated predicate without a place: the user's construct's place.
  for (const Name& n : names_) {
    if (d.where.file.empty() && d.message.find("'" + n.predicate + "'") != std::string::npos) {
      d.where = {n.location.file, static_cast<int>(n.location.line),
                 static_cast<int>(n.location.column)};
      break;
    }
  }
  if (!context.empty()) replace_all(d.message, "`state query`", context);
  d.message = translate(d.message);
  return d;
}

void KbMessages::rethrow(const kb::Error& error, const std::string& context) const {
  std::vector<kb::Diagnostic> diagnostics;
  for (const kb::Diagnostic& d : error.diagnostics()) diagnostics.push_back(translate(d, context));
  if (dynamic_cast<const kb::LimitExceeded*>(&error))
    throw kb::LimitExceeded(error.kind(), std::move(diagnostics));
  if (dynamic_cast<const kb::QueryError*>(&error))
    throw kb::QueryError(error.kind(), std::move(diagnostics));
  if (dynamic_cast<const kb::ConsultError*>(&error))
    throw kb::ConsultError(error.kind(), std::move(diagnostics));
  throw kb::Error(error.kind(), std::move(diagnostics));
}

}  // namespace rmdp::domain
