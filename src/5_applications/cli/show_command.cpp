// `rmdp show FILE [--task NAME=VALUE ...] [--map PATH] [--policy POLICY.json | --optimal]
// [--numbers] [-o PICTURE]...`: the map of a navigation task with its goal, and optionally a
// policy drawn as arrows, as text on stdout and as pictures, their format by the extension of
// their name (docs/cli.md).

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abstraction_options.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

struct ShowCommandOptions {
  TaskOptions task;
  AbstractionOptions abstraction;
  std::string map;
  std::string policy;
  bool optimal = false;
  bool numbers = false;
  std::vector<std::string> pictures;  ///< -o, in command-line order
};

// The picture formats -o writes, by the extension of the file's name.
constexpr std::pair<std::string_view, navigation::ImageFormat> kPictureFormats[] = {
    {".png", navigation::ImageFormat::png},
    {".svg", navigation::ImageFormat::svg},
};

std::optional<navigation::ImageFormat> picture_format(const std::filesystem::path& path) {
  for (const auto& [extension, format] : kPictureFormats)
    if (path.extension() == extension) return format;
  return std::nullopt;
}

CLI::Validator picture_path() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        if (picture_format(text)) return {};
        std::string known;
        for (const auto& [extension, format] : kPictureFormats)
          known += (known.empty() ? "" : " or ") + std::string(extension);
        return "the picture's format is its name's extension, " + known + ", got \"" +
               text.substr(0, 40) + "\"";
      },
      "");
}

std::string task_text(const domain::CompiledTask& task) {
  std::string out;
  for (const auto& [name, value] : task.parameters)
    out += (out.empty() ? "" : " ") + name + "=" + value;
  return out;
}

int run_show(const ShowCommandOptions& o) {
  try {
    // The paths and the map first: a bad one fails before the (slower) compilation.
    const std::filesystem::path map_path =
        o.map.empty() ? std::filesystem::path(o.task.file).replace_extension(".map")
                      : std::filesystem::path(o.map);
    try {
      check_input_file_flag("--map", map_path);
    } catch (const Error& e) {
      if (!o.map.empty()) throw;
      throw Error(std::string(e.what()) + " (the default: FILE with the extension .map)");
    }
    if (!o.policy.empty()) check_input_file_flag("--policy", o.policy);
    for (const std::string& picture : o.pictures) check_output_file_flag("--output", picture);
    const navigation::GridMap map = navigation::load_map(map_path);

    const LoadedTask loaded = load_and_compile(o.task);
    const model::TabularRmdp& model = loaded.task.model;
    const std::vector<int> cells = navigation::cells_of_states(model, map);
    std::vector<int> goals;
    for (StateId s = 0; s < model.num_states(); ++s)
      if (model.is_goal(s)) goals.push_back(cells[s]);

    std::optional<navigation::CellArrows> arrows;
    std::string policy_label;
    if (!o.policy.empty()) {
      const abstraction::Abstraction a =
          abstraction::abstract_task(loaded.task, settings_of(o.abstraction));
      const agents::PastPolicy past =
          transfer::load_past_policy(o.policy, a, loaded.task.domain_name).policy;
      arrows =
          navigation::arrows_of(map, model, cells, navigation::grounded_abstract_policy(a, past));
      policy_label = "abstract policy " + past.label() + ", grounded; " +
                     std::to_string(past.known_states()) + " of " +
                     std::to_string(a.num_abstract_states()) + " abstract states known";
    } else if (o.optimal) {
      const eval::ValueIterationResult vi = eval::value_iteration(model);
      arrows = navigation::arrows_of(map, model, cells, navigation::optimal_policy(model, vi));
      policy_label = "optimal policy (value iteration)";
    }
    const navigation::CellArrows* drawn = arrows ? &*arrows : nullptr;

    std::cout << "map " << map_path.string() << ", task " << task_text(loaded.task) << ": "
              << map.num_cells() << " cells, goal";
    for (const int g : goals) std::cout << " " << g;
    std::cout << "\n" << navigation::render_ascii(map, goals, nullptr, o.numbers);
    if (drawn)
      std::cout << "\n"
                << policy_label << ":\n"
                << navigation::render_ascii(map, goals, drawn, o.numbers);
    std::cout.flush();

    const std::string title =
        loaded.task.domain_name + " " + task_text(loaded.task) +
        (drawn ? ": " + (o.policy.empty()
                             ? std::string("optimal policy")
                             : "policy " + std::filesystem::path(o.policy).filename().string())
               : std::string());
    for (const std::string& picture : o.pictures) {
      navigation::PictureOptions options;
      options.format = *picture_format(picture);
      navigation::write_gnuplot_image(map, goals, drawn, picture, title, options);
      std::cout << "wrote " << picture << "\n";
    }
    return exit_ok;
  } catch (const navigation::MapError& e) {
    // A located message (`FILE:LINE: error: ...`) is printed as it is, like the domain's errors.
    const std::string message = e.what();
    std::cerr << (message.find(": error: ") != std::string::npos ? "" : "rmdp: error: ") << message
              << "\n";
    return exit_error;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_show_command(CLI::App& parent) {
  auto o = std::make_shared<ShowCommandOptions>();
  CLI::App* app = parent.add_subcommand("show",
                                        "Draw the map of a navigation task with its goal and "
                                        "optionally a policy as arrows (text, PNG, SVG)");
  add_task_options(*app, o->task);
  app->add_option("--map", o->map, "The map file (default: FILE with the extension .map)")
      ->type_name("PATH")
      ->check(non_empty_path());
  auto* policy = app->add_option("--policy", o->policy,
                                 "Draw this abstract policy file (rmdp-abstract-policy), grounded "
                                 "as the learners ground it")
                     ->type_name("POLICY.json")
                     ->check(non_empty_path());
  auto* optimal =
      app->add_flag("--optimal", o->optimal, "Draw the optimal policy (value iteration)");
  policy->excludes(optimal);
  optimal->excludes(policy);
  app->add_flag("--numbers", o->numbers, "Show cell numbers instead of the map's characters");
  app->add_option("-o,--output", o->pictures,
                  "Also write the map as a picture drawn by gnuplot, its format by the "
                  "extension: .png or .svg; repeatable")
      ->type_name("PICTURE")
      ->allow_extra_args(false)
      ->check(non_empty_path())
      ->check(picture_path());
  add_removed_flag(*app, "--png", "-o/--output");
  add_removed_flag(*app, "--svg", "-o/--output");
  add_abstraction_options(*app, o->abstraction);
  app->footer(
      "Exit status: 0 on success, 1 on an error, 2 on a bad command line. See docs/cli.md.");
  return {app, [o] { return run_show(*o); }};
}

}  // namespace rmdp::cli
