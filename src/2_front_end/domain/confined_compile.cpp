// load_domain + compile in a confined child; the result, or the error with its type and location,
// comes back as bytes and is rebuilt here.

#include "rmdp/2_front_end/domain/confined_compile.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::domain {
namespace {

// What the child hands back: a tag, then its fields.
enum Tag : char {
  tag_compiled = 'T',
  tag_domain_error = 'D',
  tag_syntax_error = 'S',
  tag_kb_error = 'K',
  tag_model_error = 'M',
  tag_vocabulary_error = 'V',
  tag_task_parameter_error = 'P',
  tag_settings_error = 'C',
  tag_error = 'G',
};

enum KbClass : std::uint8_t { kb_error = 0, kb_consult = 1, kb_query = 2, kb_limit = 3 };

struct Out {
  std::string bytes;
  void u8(std::uint8_t x) { bytes.push_back(static_cast<char>(x)); }
  void u64(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void text(std::string_view s) {
    u64(s.size());
    bytes += s;
  }
  void location(const SourceLocation& l) {
    text(l.file);
    u64(l.line);
    u64(l.column);
  }
};

struct In {
  std::string_view bytes;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (bytes.size() - at < n) throw Error("malformed result of the confined compile");
  }
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(bytes[at++]);
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t x = 0;
    for (int i = 0; i < 8; ++i)
      x |= std::uint64_t{static_cast<unsigned char>(bytes[at++])} << (8 * i);
    return x;
  }
  std::string text() {
    const std::uint64_t n = u64();
    need(n);
    std::string s(bytes.substr(at, n));
    at += n;
    return s;
  }
  SourceLocation location() {
    SourceLocation l;
    l.file = text();
    l.line = u64();
    l.column = u64();
    return l;
  }
};

// The source line that SyntaxError::what() quotes after its first line ("\n  LINE\n  ^").
std::string quoted_line(std::string_view what) {
  const auto first = what.find('\n');
  if (first == std::string_view::npos) return {};
  const auto begin = std::min(what.size(), first + 3);
  const auto end = what.find('\n', begin);
  return std::string(
      what.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin));
}

void put_kb_error(Out& out, KbClass cls, kb::ErrorKind kind,
                  const std::vector<kb::Diagnostic>& diagnostics) {
  out.u8(tag_kb_error);
  out.u8(cls);
  out.u8(static_cast<std::uint8_t>(kind));
  out.u64(diagnostics.size());
  for (const kb::Diagnostic& d : diagnostics) {
    out.u8(d.severity == kb::Diagnostic::Severity::warning ? 1 : 0);
    out.u8(static_cast<std::uint8_t>(d.kind));
    out.location(SourceLocation{d.where.file, static_cast<std::size_t>(std::max(0, d.where.line)),
                                static_cast<std::size_t>(std::max(0, d.where.column))});
    out.text(d.message);
  }
}

// The watchdog's hard deadline: a query still running past its time limit plus the grace period
// (a long built-in call, code that intercepts the time-limit exception) ends the child with the
// watchdog's time-limit error, which names the query and its file. A state's evaluation is named
// after the knowledge base's first source, which the compiler generates: the domain file instead.
void end_unresponsive(const std::string& path, kb::Diagnostic d) {
  if (d.where.file.empty() || d.where.file.front() == '<') d.where = kb::SourceLocation{path, 0, 0};
  Out out;
  put_kb_error(out, kb_limit, kb::ErrorKind::time_limit, {d});
  confinement::finish_now(out.bytes);
}

std::string run_in_child(const std::string& path, const PpddlInputs& ppddl,
                         const TaskAssignment& task, const CompileOptions& options,
                         const kb::EngineOptions& engine) {
  using Clock = std::chrono::steady_clock;
  Out out;
  try {
    kb::EngineOptions options_in_child = engine;
    options_in_child.on_unresponsive = [path](const kb::Diagnostic& d) {
      end_unresponsive(path, d);
    };
    kb::Engine::initialise(options_in_child);
    const auto start = Clock::now();
    Domain domain = load_domain(path, ppddl, task);
    const auto loaded = Clock::now();
    CompiledTask compiled = compile(domain, task, options);
    const auto done = Clock::now();
    out.u8(tag_compiled);
    out.u64(std::bit_cast<std::uint64_t>(std::chrono::duration<double>(loaded - start).count()));
    out.u64(std::bit_cast<std::uint64_t>(std::chrono::duration<double>(done - loaded).count()));
    out.bytes += encode(domain, compiled);
  } catch (const DomainError& e) {
    out.bytes.clear();
    out.u8(tag_domain_error);
    out.location(e.location());
    out.text(e.message());
  } catch (const dsl::SyntaxError& e) {
    out.bytes.clear();
    out.u8(tag_syntax_error);
    out.location(e.location());
    out.text(e.message());
    out.text(quoted_line(e.what()));
  } catch (const kb::Error& e) {
    out.bytes.clear();
    put_kb_error(out,
                 dynamic_cast<const kb::LimitExceeded*>(&e)  ? kb_limit
                 : dynamic_cast<const kb::QueryError*>(&e)   ? kb_query
                 : dynamic_cast<const kb::ConsultError*>(&e) ? kb_consult
                                                             : kb_error,
                 e.kind(), e.diagnostics());
  } catch (const TaskParameterError& e) {
    out.bytes.clear();
    out.u8(tag_task_parameter_error);
    out.text(e.parameter());
    out.text(e.value());
    out.text(e.problem());
  } catch (const SettingsError& e) {
    out.bytes.clear();
    out.u8(tag_settings_error);
    out.text(e.setting());
    out.text(e.problem());
  } catch (const model::ModelError& e) {
    out.bytes.clear();
    out.u8(tag_model_error);
    out.text(e.what());
  } catch (const model::VocabularyError& e) {
    out.bytes.clear();
    out.u8(tag_vocabulary_error);
    out.text(e.what());
  } catch (const rmdp::Error& e) {
    out.bytes.clear();
    out.u8(tag_error);
    out.text(e.what());
  }
  return std::move(out.bytes);
}

std::string refused_calls(const std::vector<std::string>& denied) {
  std::string out;
  for (const std::string& d : denied) {
    if (out.find(d) != std::string::npos) continue;
    out += (out.empty() ? "" : ", ") + d;
  }
  return out;
}

std::string mib(std::size_t bytes) {
  return std::to_string((bytes + (1u << 19)) >> 20) + " MiB";
}

[[noreturn]] void rethrow(In& in, char tag, const confinement::Result& result,
                          const confinement::Settings& limits) {
  std::string note = result.denied.empty()
                         ? ""
                         : "the confinement of domain code refused the system call(s) " +
                               refused_calls(result.denied) +
                               " (running programs, creating processes, network access and writing "
                               "files are not allowed)";
  // Prolog reports a failed allocation as a stack or resource error: say when that was the budget.
  if (note.empty() && result.peak_memory_bytes * 2 >= limits.memory_limit_bytes)
    note = "the confined compile had used " + mib(result.peak_memory_bytes) +
           " of its memory limit of " + mib(limits.memory_limit_bytes);
  switch (tag) {
    case tag_domain_error: {
      SourceLocation at = in.location();
      throw DomainError(std::move(at), in.text());
    }
    case tag_syntax_error: {
      SourceLocation at = in.location();
      std::string message = in.text();
      throw dsl::SyntaxError(std::move(at), std::move(message), in.text());
    }
    case tag_kb_error: {
      const std::uint8_t cls = in.u8();
      const auto kind = static_cast<kb::ErrorKind>(in.u8());
      const std::uint64_t n = in.u64();
      in.need(n);  // every diagnostic takes bytes: a count beyond the input is malformed
      std::vector<kb::Diagnostic> diagnostics(n);
      for (kb::Diagnostic& d : diagnostics) {
        d.severity =
            in.u8() == 1 ? kb::Diagnostic::Severity::warning : kb::Diagnostic::Severity::error;
        d.kind = static_cast<kb::ErrorKind>(in.u8());
        const SourceLocation at = in.location();
        d.where =
            kb::SourceLocation{at.file, static_cast<int>(at.line), static_cast<int>(at.column)};
        d.message = in.text();
      }
      if (!note.empty())
        diagnostics.push_back(kb::Diagnostic{kb::Diagnostic::Severity::error, kind, {}, note});
      switch (cls) {
        case kb_limit:
          throw kb::LimitExceeded(kind, std::move(diagnostics));
        case kb_query:
          throw kb::QueryError(kind, std::move(diagnostics));
        case kb_consult:
          throw kb::ConsultError(kind, std::move(diagnostics));
        default:
          throw kb::Error(kind, std::move(diagnostics));
      }
    }
    case tag_task_parameter_error: {
      std::string parameter = in.text();
      std::string value = in.text();
      throw TaskParameterError(std::move(parameter), std::move(value), in.text());
    }
    case tag_settings_error: {
      std::string setting = in.text();
      throw SettingsError(std::move(setting), in.text());
    }
    case tag_model_error:
      throw model::ModelError(in.text());
    case tag_vocabulary_error:
      throw model::VocabularyError(in.text());
    case tag_error:
      throw Error(in.text() + (note.empty() ? "" : "; " + note));
    default:
      throw Error("malformed result of the confined compile");
  }
}

}  // namespace

CompiledFile compile_file_confined(const std::string& path, const TaskAssignment& task,
                                   const CompileOptions& options,
                                   const ConfinedCompileSettings& settings,
                                   const PpddlInputs& ppddl) {
  if (kb::Engine::prolog_initialised())
    throw std::logic_error(
        "compile_file_confined: SWI-Prolog is already running in this process; a confined compile "
        "must start from a process without it (use compile() in-process instead)");
  // Prolog's stack limit must fit in the memory budget for its own guard to act first.
  kb::EngineOptions engine = settings.engine;
  engine.stack_limit_bytes =
      std::min(engine.stack_limit_bytes, settings.confinement.memory_limit_bytes / 2);
  // The child cannot see what makes the caller's stop return true: the caller's process asks it.
  CompileOptions in_child = options;
  in_child.stop = nullptr;
  confinement::Result result;
  try {
    result =
        confinement::run_confined([&] { return run_in_child(path, ppddl, task, in_child, engine); },
                                  settings.confinement, options.stop);
  } catch (const confinement::Error& e) {
    throw confinement::Error(e.failure(), path + ": error: " + e.what());
  } catch (const Stopped& e) {
    throw Stopped(path + ": compilation stopped: " + e.what());
  }
  In in{result.bytes};
  const char tag = static_cast<char>(in.u8());
  if (tag != tag_compiled) rethrow(in, tag, result, settings.confinement);
  // A refused call that the domain's code survived (a Prolog builtin that lost the error, a
  // failure caught by catch/3) still means the code tried to act outside the compile.
  if (!result.denied.empty())
    throw confinement::Error(
        confinement::Failure::denied,
        path + ": error: the domain's code made system calls that the confinement refused (" +
            refused_calls(result.denied) +
            "): running programs, creating processes, network access and writing files "
            "are not allowed");
  const double load_seconds = std::bit_cast<double>(in.u64());
  const double compile_seconds = std::bit_cast<double>(in.u64());
  DomainTask decoded = decode(in.bytes.substr(in.at));
  return CompiledFile{std::move(decoded.domain), std::move(decoded.task), load_seconds,
                      compile_seconds};
}

}  // namespace rmdp::domain
