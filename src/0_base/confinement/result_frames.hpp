#pragma once
// The result pipe between a confined child and its parent. The child writes frames: a type byte,
// an 8-byte little-endian length, the payload. The parent reads them all after the child ended.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rmdp::confinement::detail {

/// File descriptors of the child: 0 = /dev/null, 1 and 2 = the output pipe, 3 = the result pipe.
inline constexpr int result_fd = 3;

enum Frame : char {
  frame_result = 'R',     ///< the work's bytes
  frame_exception = 'X',  ///< what() of an exception the work threw
  frame_memory = 'M',     ///< std::bad_alloc
  frame_denied = 'D',     ///< a refused system call: its number, 4 bytes
  frame_setup = 'S',      ///< the confinement could not be set up: a message
};

inline constexpr std::size_t frame_header = 9;
/// At most this many refused calls are named in an error.
inline constexpr std::size_t max_denials = 16;

/// Writes a frame header (type and length) into out[0..frame_header).
void put_header(char* out, char type, std::uint64_t length);

/// Writes all of data, retrying on EINTR; false on an error. Async-signal-safe: used from the
/// SIGSYS handler and after std::bad_alloc.
bool write_all(int fd, const char* data, std::size_t size);

/// One frame onto result_fd (in the child).
void write_frame(char type, std::string_view payload);

/// Reports a failed setup step with errno's text and ends the child with status 125.
[[noreturn]] void setup_failed(const std::string& what);

/// The frames the child wrote: the final one (type 0 if none arrived whole) and the numbers of the
/// refused system calls, at most max_denials.
struct Frames {
  char type = 0;
  std::string payload;
  std::vector<int> denied;
};

/// Reads every complete frame of `bytes`; a frame cut short (the child died writing) ends it.
Frames parse_frames(const std::string& bytes);

}  // namespace rmdp::confinement::detail
