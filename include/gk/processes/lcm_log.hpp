#pragma once
/// Reading LCM log files (lcm-logger's format) with every length checked: a corrupt or
/// cut-short log ends with an error naming the file, the byte offset and the event,
/// never with an allocation sized by a corrupt length. Tested against liblcm's own
/// lcm_eventlog reader and writer.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace gk {

struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t timestamp = 0;  ///< Microseconds since the epoch: when the logger received it.
  std::string channel;
  std::vector<std::uint8_t> data;
  std::uint64_t offset = 0;    ///< Bytes: where the event starts in the file.
};

class LcmLogReader {
public:
  /// Throws std::runtime_error naming the path if it cannot be opened.
  explicit LcmLogReader(const std::string& path);

  enum class Status { Ok, End, Error };
  /// The next event; at Error, `error` says what is wrong, with file and byte offset.
  Status next(LogEvent& event, std::string& error);

  /// Longest channel name accepted, bytes (LCM's own limit is 63).
  static constexpr std::int32_t kMaxChannel = 256;
  /// Largest message accepted, bytes (an uncompressed 1280x720 RGB-D frame is 4.6 MB).
  static constexpr std::int32_t kMaxData = 64 * 1024 * 1024;

private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
  std::int64_t events_ = 0;
};

} // namespace gk
