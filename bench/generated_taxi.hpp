#pragma once
// A taxi-like domain for the compile-memory benchmark: a taxi on a W x W grid (fluents tx(i),
// ty(j)), P passengers each waiting at an origin, riding, or delivered at a destination (the taxi
// takes any number), four moves that slip (stay put) with probability 0.1, pick-up and drop-off
// per passenger, a cost per step and a delivery reward; the goal: every passenger delivered.
// Every taxi position with every passenger status is reachable: W^2 * 3^P states (W = 12:
// P = 4 about 1.2 * 10^4, P = 6 about 10^5, P = 8 about 9.4 * 10^5).

#include <sstream>
#include <string>

namespace rmdp::bench {

/// Reachable states of generated_taxi(width, passengers).
inline std::size_t taxi_states(int width, int passengers) {
  std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(width);
  for (int p = 0; p < passengers; ++p) n *= 3;
  return n;
}

inline std::string generated_taxi(int width, int passengers) {
  auto coordinate = [&](int k, int a, int b) { return (k * a + b) % width + 1; };
  std::ostringstream d;
  d << "domain taxi" << width << "x" << passengers << ";\n"
    << "type coord;\ntype passenger;\nconstants { 1.." << width << " : coord;";
  for (int p = 1; p <= passengers; ++p) d << " p" << p << " : passenger;";
  d << " }\n"
    << "fluent tx(coord), ty(coord), waiting(passenger), riding(passenger), "
       "delivered(passenger);\n"
    << "static succ(coord, coord), origin(passenger, coord, coord), "
       "destination(passenger, coord, coord);\n"
    << "facts {";
  for (int i = 1; i < width; ++i) d << " succ(" << i << ", " << i + 1 << ");";
  for (int p = 1; p <= passengers; ++p)
    d << " origin(p" << p << ", " << coordinate(p, 7, 1) << ", " << coordinate(p, 3, 0)
      << "); destination(p" << p << ", " << coordinate(p, 5, 3) << ", " << coordinate(p, 11, 2)
      << ");";
  d << " }\n";
  const char* moves[4][3] = {{"east", "tx", "I, J"},
                             {"west", "tx", "J, I"},
                             {"north", "ty", "I, J"},
                             {"south", "ty", "J, I"}};
  for (const auto& m : moves)
    d << "action " << m[0] << " { pre {| " << m[1] << "(I), succ(" << m[2]
      << ") |} outcome 0.9 { add " << m[1] << "(J); del " << m[1] << "(I); } outcome 0.1 { } }\n";
  d << "action pickup(P : passenger) { pre {| waiting(P), origin(P, X, Y), tx(X), ty(Y) |} "
       "outcome 1 { del waiting(P); add riding(P); } }\n"
    << "action dropoff(P : passenger) { pre {| riding(P), destination(P, X, Y), tx(X), ty(Y) |} "
       "outcome 1 { del riding(P); add delivered(P); } }\n";
  for (const auto& m : moves) d << "reward -1 on " << m[0] << ";\n";
  d << "reward -1 on pickup;\nreward 20 on dropoff;\n"
    << "goal {| \\+ waiting(_), \\+ riding(_) |};\n"
    << "initial { 1: tx(1), ty(1)";
  for (int p = 1; p <= passengers; ++p) d << ", waiting(p" << p << ")";
  d << "; }\ndiscount 0.95;\nhorizon 500;\n";
  return d.str();
}

}  // namespace rmdp::bench
