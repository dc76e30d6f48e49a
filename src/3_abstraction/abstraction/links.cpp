#include "links.hpp"

#include <algorithm>

namespace rmdp::abstraction::detail {

void link_by_map(std::span<const std::uint32_t> raw_args, std::span<const std::uint32_t> link,
                 std::uint32_t k, std::vector<std::uint32_t>& out) {
  out.clear();
  std::uint32_t fresh = k;
  for (std::size_t i = 0; i < raw_args.size(); ++i) {
    const std::uint32_t t = raw_args[i];
    if (!is_var(t)) {
      out.push_back(t);
      continue;
    }
    const std::uint32_t x = var_index(t);
    if (x < link.size() && link[x] != unlinked) {
      out.push_back(var_bit | link[x]);
      continue;
    }
    // Unlinked: the fresh variable of its first position (action atoms are short).
    std::size_t first = 0;
    while (raw_args[first] != t) ++first;
    out.push_back(first < i ? out[first] : (var_bit | fresh++));
  }
}

bool link_by_search(const Pattern& sigma, const Pattern& raw,
                    std::span<const std::uint32_t> raw_args, const model::Vocabulary& vocabulary,
                    HomSearch& search, bool& prepared, LinkScratch& scratch,
                    std::vector<std::uint32_t>& out) {
  const std::size_t k = sigma.num_vars(), nraw = raw.num_vars();
  // Only constants outside the description (an unseen door): all fresh, nothing to search.
  const auto in_description = [&](std::uint32_t t) { return is_var(t) && var_index(t) < nraw; };
  if (std::none_of(raw_args.begin(), raw_args.end(), in_description)) {
    link_by_map(raw_args, {}, static_cast<std::uint32_t>(k), out);
    return false;
  }
  if (!prepared) search.prepare(sigma, raw, vocabulary);
  prepared = true;
  auto& [preset, map, link, blocked, decided] = scratch;
  preset.assign(k, unlinked);
  link.assign(nraw, unlinked);
  blocked.assign(nraw, 0);
  decided.assign(nraw, 0);
  for (const std::uint32_t t : raw_args) {
    if (!is_var(t)) continue;
    const std::uint32_t x = var_index(t);
    if (x >= nraw || decided[x]) continue;  // outside the description, or already linked
    decided[x] = 1;
    for (std::uint32_t v = 0; v < k; ++v) {
      if (preset[v] != unlinked || sigma.var_type[v] != raw.var_type[x]) continue;
      preset[v] = var_bit | x;
      if (search.solve({}, map, true, &preset, &blocked)) {
        link[x] = v;
        break;
      }
      preset[v] = unlinked;
    }
    if (link[x] == unlinked) blocked[x] = 1;
  }
  link_by_map(raw_args, link, static_cast<std::uint32_t>(k), out);
  return true;
}

}  // namespace rmdp::abstraction::detail
