// compile(): the task's Prolog program is loaded into a module of its own, then a breadth-first
// search from b0 expands every reachable state through the state query, within the limits of
// CompileOptions (until CompileOptions::stop asks to stop), and the states found become the
// TabularRmdp.

#include "rmdp/2_front_end/domain/compiler.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <thread>

#include "kb_messages.hpp"
#include "kb_symbols.hpp"
#include "parallel_search.hpp"
#include "prolog_program.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "state_expansion.hpp"
#include "state_space.hpp"
#include "task_parameters.hpp"

namespace rmdp::domain {
namespace {

std::size_t threads_of(const CompileOptions& options) {
  if (options.threads > kb::kMaxParallelThreads)
    throw SettingsError("CompileOptions::threads", "must be at most " +
                                                       std::to_string(kb::kMaxParallelThreads) +
                                                       ", got " + std::to_string(options.threads));
  if (options.threads != 0) return options.threads;
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

class Compiler {
 public:
  Compiler(const Domain& d, const TaskAssignment& task, const CompileOptions& options)
      : d_(d),
        options_(options),
        engine_(kb::Engine::instance()),
        space_(options.max_states, d.location) {
    limits_.time_limit = options.time_limit;
    static std::atomic<unsigned> counter{0};
    module_ = "rmdp_" + std::to_string(counter++);
    messages_ = KbMessages(module_);
    parameter_values_ = resolve_task_parameters(d, task);
  }

  ~Compiler() {
    try {
      engine_.unload(module_);
    } catch (...) {
    }
  }

  CompiledTask run() {
    const auto start = std::chrono::steady_clock::now();
    make_herbrand_bases();
    const KbSymbols symbols(engine_, d_);
    std::optional<LoadedProgram> program;
    try {
      program.emplace(load_program(engine_, module_, d_, parameter_values_, messages_, limits_));
    } catch (const kb::Error& e) {
      messages_.rethrow(e);
    }
    std::optional<CompiledTask> out;
    try {
      const SearchContext context{d_,        engine_,  module_,  limits_,
                                  messages_, symbols,  *program, program->state_query,
                                  *states_,  *actions_};
      const std::size_t checks = explore(context);
      CompileStatistics statistics;
      model::TabularRmdp model = space_.build(d_, states_, actions_, statistics);
      statistics.constraint_checks = checks;
      out.emplace(
          CompiledTask{{d_.name, parameter_values_, std::move(model), d_.observed}, statistics});
    } catch (const std::bad_alloc&) {
      // Release the search's memory first: the message needs some.
      const std::size_t states = space_.size();
      const std::uint64_t transitions = space_.transitions();
      const std::uint64_t estimate = space_.estimated_bytes();
      space_.release();
      throw DomainError(d_.location, "out of memory after " + std::to_string(states) +
                                         " states and " + std::to_string(transitions) +
                                         " transitions (about " + describe_bytes(estimate) +
                                         " by the compiler's estimate); lower memory_budget or "
                                         "max_states to stop earlier");
    }
    out->statistics.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(*out);
  }

 private:
  void make_herbrand_bases() {
    try {
      states_ = std::make_shared<model::HerbrandBase>(d_.vocabulary, model::PredicateKind::state);
      actions_ = std::make_shared<model::HerbrandBase>(d_.vocabulary, model::PredicateKind::action);
    } catch (const model::VocabularyError& e) {
      // Too many ground atoms: at the declaration of the predicate the message names, if any.
      const model::Vocabulary& v = *d_.vocabulary;
      SourceLocation at = d_.location;
      for (PredicateId p = 0; p < v.num_predicates(); ++p)
        if (std::string(e.what()).find("'" + v.predicate(p).name + "'") != std::string::npos)
          at = d_.declared_at[p];
      throw DomainError(at, e.what());
    }
  }

  // Breadth-first from b0 on options_.threads threads (ParallelSearch), checking the memory
  // budget every 256 states and reporting progress, and asking options_.stop between batches;
  // returns the constraint checks made.
  std::size_t explore(const SearchContext& context) {
    try {
      StateExpander(context).add_initial_states(space_);
    } catch (const kb::Error& e) {
      messages_.rethrow(e);
    }
    std::function<void()> between_batches;
    if (options_.stop) between_batches = [this] { poll_stop(); };
    ParallelSearch search(
        space_, threads_of(options_), [this] { count_expanded(); }, std::move(between_batches));
    return search.run(engine_, [&](std::size_t worker) {
      if (worker == 0) return std::make_unique<StateExpander>(context);
      return std::make_unique<StateExpander>(
          context,
          std::make_unique<kb::StateQuery>(context.program.make_state_query(engine_, module_)));
    });
  }

  // One more state expanded: every 256 states, the memory budget and progress.
  void count_expanded() {
    const std::size_t expanded = ++expanded_;
    if (expanded % 256 != 0) return;
    const std::uint64_t needed = space_.estimated_bytes(expanded);
    if (options_.memory_budget != 0 && needed > options_.memory_budget)
      throw DomainError(
          d_.location,
          "compiling needs more memory than the budget of " +
              describe_bytes(options_.memory_budget) + " (CompileOptions::memory_budget): after " +
              std::to_string(expanded) + " of " + std::to_string(space_.size()) +
              " states found, about " + describe_bytes(needed) + " (" +
              describe_bytes(needed / std::max<std::uint64_t>(1, space_.size())) + " per state)");
    const auto now = std::chrono::steady_clock::now();
    if (options_.progress && now - last_report_ >= options_.progress_interval) {
      last_report_ = now;
      options_.progress({expanded, space_.size(), space_.transitions(), needed,
                         std::chrono::duration<double>(now - start_).count()});
    }
  }

  void poll_stop() {
    if (!options_.stop()) return;
    const std::string& file = d_.location.file;
    throw Stopped((file.empty() ? "" : file + ": ") + "compilation stopped on request after " +
                  std::to_string(expanded_) + " states expanded, " + std::to_string(space_.size()) +
                  " found");
  }

  const Domain& d_;
  CompileOptions options_;
  kb::Engine& engine_;
  kb::QueryOptions limits_;
  std::string module_;
  KbMessages messages_;
  std::vector<std::pair<std::string, std::string>> parameter_values_;
  std::shared_ptr<model::HerbrandBase> states_, actions_;
  StateSpace space_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_report_ = start_;
  std::size_t expanded_ = 0;
};

}  // namespace

CompiledTask compile(const Domain& domain, const TaskAssignment& task,
                     const CompileOptions& options) {
  return Compiler(domain, task, options).run();
}

}  // namespace rmdp::domain
