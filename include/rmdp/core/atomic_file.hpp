#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>

namespace rmdp::core {

/// Writes a file atomically: `write` fills a temporary file `TARGET.tmp-<pid>-<n>` in the target's
/// directory, which is flushed, checked and then renamed over `target`. On any error (the
/// temporary cannot be created, `write` throws or leaves the stream failed, the rename fails) the
/// temporary is removed, `target` is left as it was, and rmdp::Error (or what `write` threw)
/// propagates; the message names `target` and the reason.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write);

}  // namespace rmdp::core
