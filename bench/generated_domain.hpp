#pragma once
// The generated W x W grid domain shared by the compile and abstraction benchmarks: fluents x(i),
// y(j), a derived predicate, four moves with a 0.1 slip, static successor facts, one constraint,
// b0 uniform over a row; W^2 reachable states.

#include <sstream>
#include <string>

namespace rmdp::bench {

inline std::string generated_domain(int width) {
  std::ostringstream d;
  d << "domain grid" << width << ";\n"
    << "type coord;\nconstants { 1.." << width << " : coord; }\n"
    << "fluent x(coord), y(coord);\nderived diagonal;\nstatic succ(coord, coord);\n"
    << "facts {";
  for (int i = 1; i < width; ++i) d << " succ(" << i << ", " << i + 1 << ");";
  d << " }\n"
    << "kb {|\ndiagonal :- x(I), y(I).\n|}\n"
    << "constraint one_x {| x(A), x(B), A \\== B |}\n"
    << "action east { pre {| x(I), succ(I, J) |} outcome 0.9 { add x(J); del x(I); } outcome 0.1 { "
       "} }\n"
    << "action west { pre {| x(I), succ(J, I) |} outcome 0.9 { add x(J); del x(I); } outcome 0.1 { "
       "} }\n"
    << "action north { pre {| y(I), succ(I, J) |} outcome 0.9 { add y(J); del y(I); } outcome 0.1 "
       "{ } }\n"
    << "action south { pre {| y(I), succ(J, I) |} outcome 0.9 { add y(J); del y(I); } outcome 0.1 "
       "{ } }\n"
    << "reward 1 when {| x(" << width << "), y(" << width << ") |};\n"
    << "goal {| x(" << width << "), y(" << width << ") |};\n"
    << "initial uniform { x(1), y(J) } where {| coord(J) |};\n"
    << "discount 0.95;\nhorizon 500;\n";
  return d.str();
}

}  // namespace rmdp::bench
