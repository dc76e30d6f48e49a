#include "name_order.hpp"

#include <algorithm>
#include <numeric>

namespace rmdp::abstraction::detail {

bool natural_less(std::string_view a, std::string_view b) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && digit(a[i2])) ++i2;
      while (j2 < b.size() && digit(b[j2])) ++j2;
      std::string_view x = a.substr(i, i2 - i), y = b.substr(j, j2 - j);
      while (x.size() > 1 && x.front() == '0') x.remove_prefix(1);
      while (y.size() > 1 && y.front() == '0') y.remove_prefix(1);
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((i < a.size()) != (j < b.size())) return j < b.size();
  return a < b;  // equal up to leading zeros: bytewise
}

NameOrder::NameOrder(const model::Vocabulary& v) {
  auto ranks = [](std::size_t n, auto name_of) {
    std::vector<std::uint32_t> order(n), rank(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return natural_less(name_of(a), name_of(b));
    });
    for (std::size_t i = 0; i < n; ++i) rank[order[i]] = static_cast<std::uint32_t>(i);
    return rank;
  };
  predicate_rank = ranks(v.num_predicates(),
                         [&](std::uint32_t i) -> std::string_view { return v.predicate(i).name; });
  constant_rank = ranks(v.num_constants(),
                        [&](std::uint32_t i) -> std::string_view { return v.constant(i).name; });
  type_rank =
      ranks(v.num_types(), [&](std::uint32_t i) -> std::string_view { return v.type(i).name; });
}

}  // namespace rmdp::abstraction::detail
