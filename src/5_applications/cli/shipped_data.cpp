#include "shipped_data.hpp"

#include <algorithm>
#include <system_error>

#include "rmdp/0_base/base/error.hpp"

#ifndef RMDP_DATA_FROM_BIN
#error "RMDP_DATA_FROM_BIN must be defined (the path from the installed programs to the data)"
#endif

namespace rmdp::cli {
namespace fs = std::filesystem;
namespace {

bool is_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool exists_at_all(const fs::path& path) {
  std::error_code ec;
  return fs::symlink_status(path, ec).type() != fs::file_type::not_found;
}

const char* extension_of(ShippedKind kind) {
  return kind == ShippedKind::domain ? ".rmdp" : ".toml";
}

const char* noun_of(ShippedKind kind) {
  return kind == ShippedKind::domain ? "domain" : "experiment";
}

const char* article_of(ShippedKind kind) {
  return kind == ShippedKind::domain ? "a" : "an";
}

/// The folders that hold the files of a kind: domains/, or each folder of examples/.
std::vector<fs::path> folders_of(const fs::path& data, ShippedKind kind) {
  if (kind == ShippedKind::domain) return {data / "domains"};
  std::vector<fs::path> folders;
  std::error_code ec;
  for (fs::directory_iterator it(data / "examples", ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec)) folders.push_back(it->path());
  std::sort(folders.begin(), folders.end());
  return folders;
}

}  // namespace

std::optional<fs::path> shipped_data_dir() {
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path data = (program.parent_path() / RMDP_DATA_FROM_BIN).lexically_normal();
  if (!fs::is_directory(data, ec)) return std::nullopt;
  return data;
}

std::vector<std::string> shipped_names(const fs::path& data, ShippedKind kind) {
  std::vector<std::string> names;
  for (const fs::path& folder : folders_of(data, kind)) {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == extension_of(kind) && is_file(it->path()))
        names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string resolve_shipped(const std::string& argument, ShippedKind kind,
                            const std::optional<fs::path>& data) {
  const fs::path given(argument);
  // A folder can be no domain or experiment file: a folder of that name (a study's output folder,
  // say) does not hide the shipped file.
  std::error_code ec;
  if (!data || argument.empty() || given.has_parent_path() ||
      (exists_at_all(given) && !fs::is_directory(given, ec)))
    return argument;
  fs::path name = given;
  if (name.extension() == extension_of(kind)) name.replace_extension();
  if (name.empty() || name == "." || name == "..") return argument;
  for (const fs::path& folder : folders_of(*data, kind)) {
    const fs::path candidate = folder / (name.string() + extension_of(kind));
    if (is_file(candidate)) return candidate.string();
  }
  return argument;
}

std::string resolve_shipped(const std::string& argument, ShippedKind kind) {
  return resolve_shipped(argument, kind, shipped_data_dir());
}

void require_shipped_or_existing(const std::string& what, const std::string& path, ShippedKind kind,
                                 const std::optional<fs::path>& data) {
  if (exists_at_all(path)) return;
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  std::string message = what + " \"" + path + "\": no such file";
  if (!ec) message += " (resolved to " + absolute.string() + ")";
  if (!fs::path(path).has_parent_path()) {
    const std::vector<std::string> names =
        data ? shipped_names(*data, kind) : std::vector<std::string>{};
    if (!data) {
      message += ", and the data shipped with rmdp were not found beside the program";
    } else if (names.empty()) {
      message += std::string(", and no ") + noun_of(kind) + " is shipped in " + data->string();
    } else {
      message +=
          std::string(", nor ") + article_of(kind) + " " + noun_of(kind) + " shipped with rmdp (";
      for (std::size_t k = 0; k < names.size(); ++k) message += (k == 0 ? "" : ", ") + names[k];
      message += ")";
    }
  }
  throw Error(message);
}

void require_shipped_or_existing(const std::string& what, const std::string& path,
                                 ShippedKind kind) {
  require_shipped_or_existing(what, path, kind, shipped_data_dir());
}

}  // namespace rmdp::cli
