#pragma once
// A generated logistics domain for the evaluation benchmark: trucks drive between locations
// (roads inside a city connect all its locations, a highway joins the first locations of
// neighbouring cities; a drive fails with probability 0.1), packages are loaded into and unloaded
// from trucks, the goal is every package at its destination. Every placement of the trucks and
// the packages (at a location or in a truck) is reachable: locations^trucks * (locations +
// trucks)^packages states, 4^2 * 6^4 = 20,736 for the defaults. Each state's successors lie in
// every direction of the state space, which is what makes a sparse LU fill in.

#include <sstream>
#include <string>

namespace rmdp::bench {

struct LogisticsSize {
  int trucks = 2;
  int packages = 4;
  int cities = 2;
  int locations_per_city = 2;
};

inline std::string generated_logistics(const LogisticsSize& size) {
  const int locations = size.cities * size.locations_per_city;
  const auto location = [&](int city, int k) {
    return "l" + std::to_string(city * size.locations_per_city + k + 1);
  };
  std::ostringstream d;
  d << "domain logistics;\n"
    << "type location;\ntype truck;\ntype package;\n"
    << "constants {\n  l1..l" << locations << " : location;\n  t1..t" << size.trucks
    << " : truck;\n  p1..p" << size.packages << " : package;\n}\n"
    << "fluent truck_at(truck, location), pkg_at(package, location), in(package, truck);\n"
    << "derived delivered;\n"
    << "static road(location, location), destination(package, location);\n"
    << "facts {";
  for (int c = 0; c < size.cities; ++c) {
    for (int i = 0; i < size.locations_per_city; ++i)
      for (int j = 0; j < size.locations_per_city; ++j)
        if (i != j) d << " road(" << location(c, i) << ", " << location(c, j) << ");";
    if (c + 1 < size.cities)
      d << " road(" << location(c, 0) << ", " << location(c + 1, 0) << "); road("
        << location(c + 1, 0) << ", " << location(c, 0) << ");";
  }
  // Package i starts at location i and is bound for the location half-way round.
  for (int p = 0; p < size.packages; ++p)
    d << " destination(p" << p + 1 << ", l" << (p + locations / 2) % locations + 1 << ");";
  d << " }\n"
    << "kb {|\ndelivered :- \\+ ( destination(P, L), \\+ pkg_at(P, L) ).\n|}\n"
    << "action drive(T : truck, To : location) {\n"
    << "  pre {| truck_at(T, From), road(From, To) |};\n"
    << "  outcome 0.9 { add truck_at(T, To); del truck_at(T, From); }\n"
    << "  outcome 0.1 { }\n}\n"
    << "action load(P : package, T : truck) {\n"
    << "  pre {| truck_at(T, L), pkg_at(P, L) |};\n"
    << "  outcome 1 { add in(P, T); del pkg_at(P, L); }\n}\n"
    << "action unload(P : package, T : truck) {\n"
    << "  pre {| truck_at(T, L), in(P, T) |};\n"
    << "  outcome 1 { add pkg_at(P, L); del in(P, T); }\n}\n"
    << "goal {| delivered |};\n"
    << "reward 1 when {| delivered |};\n"
    << "initial { 1:";
  for (int t = 0; t < size.trucks; ++t)
    d << (t ? "," : "") << " truck_at(t" << t + 1 << ", l" << t % locations + 1 << ")";
  for (int p = 0; p < size.packages; ++p)
    d << ", pkg_at(p" << p + 1 << ", l" << p % locations + 1 << ")";
  d << "; }\n"
    << "discount 0.95;\nhorizon 500;\n";
  return d.str();
}

}  // namespace rmdp::bench
