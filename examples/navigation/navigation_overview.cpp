#include "navigation_overview.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "navigation_numbers.hpp"
#include "navigation_series.hpp"
#include "rmdp/0_base/base/version.hpp"

namespace navigation_claims {

namespace {

using Json = nlohmann::json;

std::string csv_field(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string padded(const std::string& text, std::size_t width) {
  // Width in characters of the UTF-8 text, not bytes.
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;
  return text + std::string(width > chars ? width - chars : 0, ' ');
}

std::string without_trailing_spaces(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::size_t last = end;
    while (last > start && text[last - 1] == ' ') --last;
    out.append(text, start, last - start);
    if (end < text.size()) out += '\n';
    start = end + 1;
  }
  return out;
}

Json decisions(const std::vector<Claim>& claims) {
  Json out = Json::array();
  for (const Claim& c : claims)
    out.push_back({{"id", c.id}, {"holds", c.holds}, {"figures", c.figures}});
  return out;
}

// One line per claim (or criterion), a column per variant.
void table(std::ostringstream& out, const std::vector<VariantResult>& variants,
           const std::vector<Claim> Analysis::*what, const char* yes, const char* no) {
  out << "  " << padded("", 26);
  for (const VariantResult& v : variants) out << padded(v.study->variant.column, 9);
  out << "\n";
  const std::vector<Claim>& first = variants.front().analysis->*what;
  for (std::size_t i = 0; i < first.size(); ++i) {
    out << "  " << padded(first[i].id, 26);
    for (const VariantResult& v : variants)
      out << padded((v.analysis->*what).at(i).holds ? yes : no, 9);
    out << "\n";
  }
}

}  // namespace

std::string variants_csv(const std::vector<VariantResult>& variants) {
  std::ostringstream out;
  out << "variant,label,claim,holds,figures\n";
  for (const VariantResult& v : variants)
    for (const std::vector<Claim>* list : {&v.analysis->claims, &v.analysis->criteria})
      for (const Claim& c : *list)
        out << v.study->variant.column << ',' << csv_field(v.study->variant.label) << ',' << c.id
            << ',' << (c.holds ? "true" : "false") << ',' << csv_field(c.figures) << '\n';
  return out.str();
}

std::string overview_report(const std::vector<VariantResult>& variants,
                            const std::string& command) {
  const NavigationStudy& first = *variants.front().study;
  std::ostringstream out;
  out << "The paper's claims on " << variants.size() << " variants of the study "
      << first.folder.string() << "\ncommand: " << command << "\n";
  out << "each variant's report, tables and figures are in its folder (-o/<label>/)\n\n";
  out << "Variants\n";
  std::size_t width = 0;
  for (const VariantResult& v : variants) width = std::max(width, v.study->variant.label.size());
  for (const VariantResult& v : variants)
    out << "  " << padded(v.study->variant.column, 4) << padded(v.study->variant.label, width + 2)
        << settings_text(v.study->variant) << "\n";
  out << "\nThe paper's claims (a difference counts only when the 95% CIs do not overlap)\n";
  table(out, variants, &Analysis::claims, "holds", "FAILS");
  out << "\nSearch criteria: all claims; |S_ab| in " << paper_abstract_states_min << "-"
      << paper_abstract_states_max << " on every goal; S2L-RL with reuse within "
      << fixed(100.0 * usage_tolerance, 0) << " points of 86/10/4\n";
  table(out, variants, &Analysis::criteria, "met", "NOT MET");
  out << "\n|S_ab| per goal\n  " << padded("goal", 8);
  for (const VariantResult& v : variants) out << padded(v.study->variant.column, 6);
  out << "\n";
  for (std::size_t t = 0; t < first.tasks.size(); ++t) {
    out << "  " << padded(first.tasks[t]->goal, 8);
    for (const VariantResult& v : variants)
      for (const auto& task : v.study->tasks)
        if (task->goal == first.tasks[t]->goal)
          out << padded(std::to_string(task->abstraction.num_abstract_states()), 6);
    out << "\n";
  }
  out << "\nS2L-RL with reuse: usage over all episodes (concrete / past / abstract), concrete "
         "after "
         "episode "
      << usage_split << "\n";
  for (const VariantResult& v : variants) {
    const Numbers& x = v.analysis->numbers;
    out << "  " << padded(v.study->variant.column, 4) << fixed(100.0 * x.share_all[0][0], 1)
        << "% / " << fixed(100.0 * x.share_all[0][2], 1) << "% / "
        << fixed(100.0 * x.share_all[0][1], 1) << "%   " << percent(x.share_late[0][0]) << "\n";
  }
  return without_trailing_spaces(out.str());
}

Json variant_entry(const VariantResult& v, const std::string& folder) {
  const Variant& variant = v.study->variant;
  Json sizes = Json::object();
  for (const auto& task : v.study->tasks)
    sizes[task->goal] = task->abstraction.num_abstract_states();
  return {{"column", variant.column},
          {"label", variant.label},
          {"task_parameters", assignments_json(variant.task_parameters)},
          {"swept", assignments_json(variant.swept)},
          {"folder", folder},
          {"abstract_states", sizes},
          {"claims", decisions(v.analysis->claims)},
          {"criteria", decisions(v.analysis->criteria)}};
}

Json overview_summary(const std::vector<VariantResult>& variants, const std::string& command) {
  Json j;
  j["format"] = "rmdp-navigation-claims";
  j["format_version"] = 2;
  j["rmdp_version"] = rmdp::version();
  j["command"] = command;
  j["study"] = variants.front().study->folder.string();
  j["variants"] = Json::array();
  for (const VariantResult& v : variants)
    j["variants"].push_back(variant_entry(v, v.study->variant.label));
  return j;
}

}  // namespace navigation_claims
