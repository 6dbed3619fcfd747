#include "gk/processes/lcm_log.hpp"

#include <array>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace gk {
namespace {

constexpr std::uint32_t kSync = 0xEDA1DA01u;  // LCM's event log magic
constexpr std::uint64_t kHeader = 4 + 8 + 8 + 4 + 4;

std::uint64_t be(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

} // namespace

LcmLogReader::LcmLogReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  std::error_code ec;
  if (!in_ || std::filesystem::is_directory(path, ec))
    throw std::runtime_error(fmt::format("{}: cannot open the log file", path));
  size_ = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: {}", path, ec.message()));
}

LcmLogReader::Status LcmLogReader::next(LogEvent& event, std::string& error) {
  if (offset_ == size_) return Status::End;
  const std::uint64_t left = size_ - offset_;
  if (left < kHeader) {
    error = fmt::format("{}: byte {}: event {} cut short ({} bytes left, a header needs {})", path_, offset_,
                        events_ + 1, left, kHeader);
    return Status::Error;
  }
  std::array<std::uint8_t, kHeader> h{};
  in_.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  if (!in_) {
    error = fmt::format("{}: byte {}: read failed", path_, offset_);
    return Status::Error;
  }
  const auto sync = static_cast<std::uint32_t>(be(h.data(), 4));
  if (sync != kSync) {
    error = fmt::format("{}: byte {}: event {} does not start with LCM's sync word (0x{:08X}, not 0x{:08X}): not an "
                        "LCM log, or corrupt",
                        path_, offset_, events_ + 1, sync, kSync);
    return Status::Error;
  }
  const auto channel_len = static_cast<std::int32_t>(static_cast<std::uint32_t>(be(h.data() + 20, 4)));
  const auto data_len = static_cast<std::int32_t>(static_cast<std::uint32_t>(be(h.data() + 24, 4)));
  if (channel_len <= 0 || channel_len > kMaxChannel || data_len < 0 || data_len > kMaxData) {
    error = fmt::format("{}: byte {}: event {} has a channel of {} bytes and data of {} bytes (at most {} and {}): "
                        "corrupt",
                        path_, offset_, events_ + 1, channel_len, data_len, kMaxChannel, kMaxData);
    return Status::Error;
  }
  const std::uint64_t body = static_cast<std::uint64_t>(channel_len) + static_cast<std::uint64_t>(data_len);
  if (left - kHeader < body) {
    error = fmt::format("{}: byte {}: event {} cut short (needs {} bytes, {} left)", path_, offset_, events_ + 1,
                        kHeader + body, left);
    return Status::Error;
  }
  event.offset = offset_;
  event.eventnum = static_cast<std::int64_t>(be(h.data() + 4, 8));
  event.timestamp = static_cast<std::int64_t>(be(h.data() + 12, 8));
  event.channel.resize(static_cast<std::size_t>(channel_len));
  in_.read(event.channel.data(), channel_len);
  event.data.resize(static_cast<std::size_t>(data_len));
  in_.read(reinterpret_cast<char*>(event.data.data()), data_len);
  if (!in_) {
    error = fmt::format("{}: byte {}: read failed", path_, offset_);
    return Status::Error;
  }
  offset_ += kHeader + body;
  ++events_;
  return Status::Ok;
}

} // namespace gk
