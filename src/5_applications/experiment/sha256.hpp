#pragma once
// SHA-256 digests (OpenSSL EVP), as lowercase hex: the hashes of domain files and of resolved run
// settings. Internal to the experiment module.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rmdp::experiment::detail {

/// SHA-256 of `bytes`, 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

/// SHA-256 of the file's bytes; nullopt when it cannot be read.
std::optional<std::string> file_sha256_hex(const std::filesystem::path& file);

}  // namespace rmdp::experiment::detail
