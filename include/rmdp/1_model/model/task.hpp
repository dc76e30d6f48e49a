#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::model {

/// One task of a relational domain as plain data: the tabular RMDP over the states reachable from
/// b0, the names it was made from, and the predicates an abstraction may observe. This is what a
/// front end hands to the abstraction and learning layers, whichever language the domain was
/// written in.
struct Task {
  std::string domain_name;
  /// Every task parameter with its effective value (given or default), in declaration order.
  std::vector<std::pair<std::string, std::string>> parameters;
  TabularRmdp model;
  std::vector<bool> observed;  ///< per PredicateId: may an abstract state mention it?
};

}  // namespace rmdp::model
