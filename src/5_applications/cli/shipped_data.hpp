#pragma once
// The data installed with rmdp (domains, knowledge bases, experiment files) and the short names
// by which a command line may name them: `rmdp check navigation` is
// <data>/domains/navigation.rmdp. The libraries take plain paths; only the command line, which
// knows where its own program lies, looks names up here.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rmdp::cli {

enum class ShippedKind {
  domain,      ///< <data>/domains/NAME.rmdp
  experiment,  ///< <data>/examples/*/NAME.toml
};

/// The folder of the shipped data: <folder of the running program>/RMDP_DATA_FROM_BIN, the
/// install layout's path from the programs to the data (share/rmdp beside bin/, so that a prefix
/// can be moved as a whole). std::nullopt when that folder does not exist.
std::optional<std::filesystem::path> shipped_data_dir();

/// The short names of one kind found in `data`, sorted: the stems of domains/*.rmdp or of
/// examples/*/*.toml.
std::vector<std::string> shipped_names(const std::filesystem::path& data, ShippedKind kind);

/// The file a command-line argument names. `argument` itself when it has a folder part or
/// something other than a folder of that name exists; otherwise the shipped file of that short name
/// ("navigation" or "navigation.rmdp"; "navigation" or "navigation.toml" for experiments) when
/// `data` has one; otherwise `argument` unchanged.
std::string resolve_shipped(const std::string& argument, ShippedKind kind,
                            const std::optional<std::filesystem::path>& data);

/// resolve_shipped with the running program's data folder.
std::string resolve_shipped(const std::string& argument, ShippedKind kind);

/// Throws rmdp::Error when nothing of the name `path` exists, naming the argument `what` (FILE,
/// EXPERIMENT), the path, and the short names that `data` offers:
///   FILE "navigaton": no such file (resolved to /home/me/navigaton), nor a domain shipped with
///   rmdp (blocksworld, keys_doors, navigation)
void require_shipped_or_existing(const std::string& what, const std::string& path, ShippedKind kind,
                                 const std::optional<std::filesystem::path>& data);

/// require_shipped_or_existing with the running program's data folder.
void require_shipped_or_existing(const std::string& what, const std::string& path,
                                 ShippedKind kind);

}  // namespace rmdp::cli
