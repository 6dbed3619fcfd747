#pragma once
// Test support: LCM's UDP packets built by hand, and sent to a udpm:// URL's group on
// loopback, for the receive filter's tests (gk/processes/lcm_guard.hpp) and lcm_inject.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace gk::test {

inline void put32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}
inline void put16(std::vector<unsigned char>& b, std::uint16_t v) {
  b.push_back(static_cast<unsigned char>(v >> 8));
  b.push_back(static_cast<unsigned char>(v));
}

// An LC03 fragment: its header (seqno 7), the channel name on fragment 0, then `bytes` of data.
inline std::vector<unsigned char> lcmFragment(std::uint32_t size, std::uint32_t offset, std::uint16_t no,
                                              std::uint16_t of, std::size_t bytes,
                                              const std::string& channel = "GK_PLAN") {
  std::vector<unsigned char> b;
  put32(b, 0x4c433033);
  put32(b, 7);
  put32(b, size);
  put32(b, offset);
  put16(b, no);
  put16(b, of);
  if (no == 0) b.insert(b.end(), channel.begin(), channel.end() + 1);
  b.resize(b.size() + bytes, 0x55);
  return b;
}

// The datagrams of issue 18 item 1: a fragment 0 on `channel` (liblcm keeps a buffer for the
// message only if the process subscribes to it), then a fragment at offset 2^32 - 16, whose
// offset + size wraps.
inline std::vector<std::vector<unsigned char>> hostileLcmFragments(const std::string& channel) {
  return {lcmFragment(100000, 0, 0, 2, 1000, channel), lcmFragment(100000, 0xfffffff0u, 1, 2, 1000)};
}

// Sends each packet to the group of a udpm:// URL ("udpm://239.255.76.67:7667?ttl=0"),
// TTL 0 with loopback. True for other URLs (nothing to send to); false if a send failed.
inline bool sendToUdpmGroup(const std::string& url, const std::vector<std::vector<unsigned char>>& packets) {
  if (url.rfind("udpm://", 0) != 0) return true;
  const std::size_t q = url.find('?');
  const std::string addr = url.substr(7, q == std::string::npos ? std::string::npos : q - 7);
  const std::size_t colon = addr.find(':');
  const int port = colon == std::string::npos ? 7667 : std::atoi(addr.c_str() + colon + 1);
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return false;
  const unsigned char ttl = 0, loop = 1;
  ::setsockopt(s, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ::setsockopt(s, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  bool ok = ::inet_pton(AF_INET, addr.substr(0, colon).c_str(), &to.sin_addr) == 1;
  for (const std::vector<unsigned char>& p : packets)
    ok = ok && ::sendto(s, p.data(), p.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
                   static_cast<ssize_t>(p.size());
  ::close(s);
  return ok;
}

}  // namespace gk::test
