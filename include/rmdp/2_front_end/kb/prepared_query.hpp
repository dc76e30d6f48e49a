// rmdp::kb prepared queries: a goal parsed and checked once, run many times.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/options.hpp"
#include "rmdp/2_front_end/kb/value.hpp"

namespace rmdp::kb {

class Engine;
namespace detail {
struct PreparedQueryState;  // the recorded goal and what runs it (src/2_front_end/kb)
}  // namespace detail

// Made by Engine::prepare; bound to the engine and to the thread that made it.
class PreparedQuery {
 public:
  PreparedQuery(PreparedQuery&&) noexcept;
  PreparedQuery& operator=(PreparedQuery&&) noexcept;
  PreparedQuery(const PreparedQuery&) = delete;
  PreparedQuery& operator=(const PreparedQuery&) = delete;
  ~PreparedQuery();

  // `arguments` bind the parameters given to Engine::prepare, in order.
  Solutions all(std::span<const Value> arguments = {}, const QueryOptions& opts = {});
  bool succeeds(std::span<const Value> arguments = {}, const QueryOptions& opts = {});
  // The reported variables, in the order of the values of a solution row.
  [[nodiscard]] const std::vector<std::string>& variables() const noexcept;

 private:
  friend class Engine;
  explicit PreparedQuery(std::unique_ptr<detail::PreparedQueryState> state);
  std::unique_ptr<detail::PreparedQueryState> state_;
};

}  // namespace rmdp::kb
