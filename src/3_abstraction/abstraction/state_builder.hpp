#pragma once
// The state phase of building an Abstraction: each ground state's described atoms, its abstract
// state sigma, and with linked action variables the alpha of each of its (s, a) pairs. Not
// installed: Abstraction's constructor runs it and takes its results.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "canonical.hpp"
#include "core.hpp"
#include "homomorphism.hpp"
#include "links.hpp"
#include "pattern.hpp"
#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction::detail {

/// Abstracts every state of a model once (run()). The results are public and in discovery order:
/// the Abstraction renumbers sigmas and alphas by name.
class StateBuilder {
 public:
  StateBuilder(const model::TabularRmdp& model, const DescriptionView& view, Semantics semantics,
               bool linked);

  /// Fills the results; adds to the statistics' pattern, leaf and link-search figures.
  void run(AbstractionStatistics& statistics);

  std::vector<AbstractStateId> sigma_of;  ///< per state
  std::vector<AbstractState> sigmas;
  std::vector<std::string> sigma_names;
  std::vector<std::size_t> view_offset;  ///< CSR of the described atoms per state
  std::vector<AtomId> view_atom;
  std::vector<AbstractActionId> alpha_of_pair;  ///< linked only: per (s, a) pair
  std::vector<AbstractAction> alphas;           ///< linked only
  std::vector<std::string> alpha_names;         ///< linked only

 private:
  using KeyMap = std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash>;

  std::uint32_t decode(AtomId id);
  void describe(StateId s, std::uint32_t epoch);
  void raw_pattern_of_key(Pattern& out) const;
  std::uint32_t classify(bool& seen_before, AbstractionStatistics& statistics);
  void decode_actions();
  std::span<const std::uint32_t> action_atom(ActionId a) const;
  void raw_args_of(std::span<const std::uint32_t> atom, std::uint32_t epoch, std::uint32_t nraw);
  void link_actions(StateId s, std::uint32_t r, bool seen_before, std::uint32_t epoch,
                    AbstractionStatistics& statistics);
  std::uint32_t intern_alpha(std::span<const std::uint32_t> terms);

  const model::TabularRmdp& model_;
  const model::Vocabulary& v_;
  const DescriptionView& view_;
  Semantics semantics_;
  bool linked_;
  Canonicalizer canon_;
  CoreReducer cores_;

  // Decoded atoms, memoised by id: [predicate, arguments...] at offset decode(id) of `decoded_`.
  // The index is a dense table when the Herbrand base is small next to the model, else a hash map.
  bool dense_;
  std::vector<std::uint32_t> dense_at_;
  std::unordered_map<AtomId, std::uint32_t> decoded_at_;
  std::vector<std::uint32_t> decoded_;

  // Raw patterns (key -> index into raw_sigma_); per raw pattern its sigma and, in linked mode,
  // how its variables are linked: raw_link_[raw_link_offset_[r] ..] is raw variable -> sigma
  // variable when sigma has exactly one embedding into the raw pattern, and raw_link_offset_[r] ==
  // unique_link_none when the link needs a search (link_by_search).
  static constexpr std::size_t unique_link_none = ~std::size_t{0};
  KeyMap raw_cache_, canonical_index_;
  std::vector<std::uint32_t> raw_sigma_;
  std::vector<std::size_t> raw_link_offset_;
  std::vector<std::uint32_t> raw_link_;
  std::vector<Pattern> sigma_pattern_;  // linked mode: the canonical patterns, by discovery id
  // The state being abstracted: its raw key ([atoms...] separator [variable types...]), and per
  // constant its raw variable, valid where stamp_ holds the state's epoch.
  std::vector<std::uint32_t> key_, canonical_key_;
  std::vector<std::uint32_t> var_of_, stamp_;
  std::vector<TypeId> var_types_;
  Pattern raw_, reduced_, canonical_;

  // Linked mode: the ground actions' atoms decoded once, alpha interned by its terms.
  std::vector<std::uint32_t> action_offset_, action_terms_;
  KeyMap alpha_index_, searched_;
  std::vector<std::uint32_t> raw_args_, alpha_terms_, alpha_key_, search_key_;
  HomSearch search_;
  LinkScratch scratch_;
};

}  // namespace rmdp::abstraction::detail
