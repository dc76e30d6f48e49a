#include "result_frames.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rmdp::confinement::detail {

void put_header(char* out, char type, std::uint64_t length) {
  out[0] = type;
  for (int i = 0; i < 8; ++i) out[1 + i] = static_cast<char>((length >> (8 * i)) & 0xff);
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void write_frame(char type, std::string_view payload) {
  char header[frame_header];
  put_header(header, type, payload.size());
  write_all(result_fd, header, sizeof header);
  write_all(result_fd, payload.data(), payload.size());
}

void setup_failed(const std::string& what) {
  write_frame(frame_setup, what + ": " + std::strerror(errno));
  ::_exit(125);
}

Frames parse_frames(const std::string& bytes) {
  Frames out;
  std::size_t at = 0;
  while (bytes.size() - at >= frame_header) {
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i)
      length |= std::uint64_t{static_cast<unsigned char>(bytes[at + 1 + i])} << (8 * i);
    if (bytes.size() - at - frame_header < length) break;  // cut short: the child died writing
    const char type = bytes[at];
    const std::string_view payload(bytes.data() + at + frame_header, length);
    at += frame_header + length;
    if (type == frame_denied && length == 4) {
      std::uint32_t number = 0;
      for (int i = 0; i < 4; ++i)
        number |= std::uint32_t{static_cast<unsigned char>(payload[i])} << (8 * i);
      if (out.denied.size() < max_denials) out.denied.push_back(static_cast<int>(number));
    } else {
      out.type = type;
      out.payload = std::string(payload);
    }
  }
  return out;
}

}  // namespace rmdp::confinement::detail
