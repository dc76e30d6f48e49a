#include "overrides.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <utility>

namespace rmdp::experiment::detail {
namespace {

std::vector<std::string> segments_of(const std::string& key) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return segments;
}

bool all_digits(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  });
}

/// The element of an array of tables that `segment` names: by position or by its `name`.
toml::table* element(toml::array& array, const std::string& segment, std::size_t& index) {
  for (std::size_t i = 0; i < array.size(); ++i) {
    toml::table* entry = array.get(i)->as_table();
    if (entry == nullptr) continue;
    const toml::node* name = entry->get("name");
    const bool named = name != nullptr && name->is_string() && name->as_string()->get() == segment;
    if (named || (all_digits(segment) && std::to_string(i) == segment)) {
      index = i;
      return entry;
    }
  }
  return nullptr;
}

class OverrideApplier {
 public:
  OverrideApplier(std::size_t number, const ExperimentOverride& o, const TomlPlaces& places)
      : number_(number), override_(o), places_(places) {}

  [[noreturn]] void fail_here(const std::string& problem) const {
    Place place = places_.at(toml::source_region{}, override_.key);
    place.override_number = number_;
    place.override_key = override_.key;
    place.override_target = override_.key;
    fail(place, problem);
  }

  /// The table the last segment is set in, and the key path of the target (as errors name it).
  std::pair<toml::table*, std::string> parent(toml::table& root,
                                              const std::vector<std::string>& segments) const {
    toml::table* table = &root;
    std::string path;
    for (std::size_t s = 0; s + 1 < segments.size(); ++s) {
      const std::string& segment = segments[s];
      toml::node* node = table->get(segment);
      const std::string here = child_key(path, segment);
      if (node == nullptr && s == 0 && (segment == "algorithm" || segment == "domain"))
        fail_here("the file has no [[" + segment + "]] entries");
      if (node == nullptr) {
        table->insert(segment, toml::table{});
        node = table->get(segment);
      }
      if (toml::array* array = node->as_array()) {
        if (s + 2 >= segments.size())
          fail_here(here + " holds entries: name one by its name or position, then a key");
        std::size_t index = 0;
        table = element(*array, segments[++s], index);
        if (table == nullptr)
          fail_here("no entry of " + here + " is named or numbered " + segments[s]);
        path = element_key(here, index);
        continue;
      }
      table = node->as_table();
      if (table == nullptr) fail_here(here + " is " + type_name(*node) + ", not a table");
      path = here;
    }
    return {table, child_key(path, segments.back())};
  }

  void apply(toml::table& root, TomlPlaces& places) const {
    const std::vector<std::string> segments = segments_of(override_.key);
    if (std::any_of(segments.begin(), segments.end(),
                    [](const std::string& s) { return s.empty(); }))
      fail_here("the key must be a dotted path such as experiment.runs or algorithm.NAME.epsilon");
    toml::table parsed;
    try {
      parsed = toml::parse("value = " + override_.value, override_source(number_));
    } catch (const toml::parse_error& e) {
      fail_here("the value " + override_.value + " is not a TOML value (" +
                std::string(e.description()) + "); a string is written in quotes: \"text\"");
    }
    if (parsed.size() != 1)
      fail_here("the value " + override_.value + " is more than one TOML value");
    auto [table, target] = parent(root, segments);
    places.add_override(number_, OverrideNames{override_.key, target});
    toml::node& value = *parsed.get("value");
    toml::key name(segments.back(), toml::source_region(value.source()));
    value.visit([&](auto&& v) { table->insert_or_assign(std::move(name), std::move(v)); });
  }

 private:
  std::size_t number_;
  const ExperimentOverride& override_;
  const TomlPlaces& places_;
};

}  // namespace

void apply_overrides(toml::table& root, const std::vector<ExperimentOverride>& overrides,
                     TomlPlaces& places) {
  for (std::size_t i = 0; i < overrides.size(); ++i)
    OverrideApplier(i + 1, overrides[i], places).apply(root, places);
}

}  // namespace rmdp::experiment::detail
