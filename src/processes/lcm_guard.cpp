#include "gk/processes/lcm_guard.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <linux/filter.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace gk {
namespace {

// Offsets in the packet the filter sees: a UDP socket's filter starts at the UDP header.
constexpr std::uint32_t kUdp = 8;                  // UDP header bytes
constexpr std::uint32_t kMagicShort = 0x4c433032;  // "LC02"
constexpr std::uint32_t kMagicLong = 0x4c433033;   // "LC03"
// LC03 header (big endian): magic, msg_seqno, msg_size, fragment_offset (u32 each),
// fragment_no, fragments_in_msg (u16 each): 20 bytes.
constexpr std::uint32_t kLongHeader = 20;
constexpr std::uint32_t kMsgSize = kUdp + 8, kOffset = kUdp + 12, kFragNo = kUdp + 16, kFrags = kUdp + 18;

// Drops (returns 0) all but LC02 and sound LC03 fragments: msg_size at most the maximum,
// offset below msg_size, fragment_no below fragments_in_msg; fragment 0 at offset 0 (it
// also carries the channel name, which liblcm subtracts; at offset 0 its own check cannot
// wrap), any other's bytes within msg_size - offset (so that offset + bytes cannot wrap
// either). A load past the end of the packet ends the program with 0 (drop).
std::vector<sock_filter> program() {
  constexpr std::uint16_t ldw = BPF_LD | BPF_W | BPF_ABS, ldh = BPF_LD | BPF_H | BPF_ABS;
  constexpr std::uint16_t jeq = BPF_JMP | BPF_JEQ | BPF_K, jgt = BPF_JMP | BPF_JGT | BPF_K;
  constexpr std::uint16_t jge_x = BPF_JMP | BPF_JGE | BPF_X, jgt_x = BPF_JMP | BPF_JGT | BPF_X;
  return {
      /*  0 */ BPF_STMT(ldw, kUdp),                         // A = magic
      /*  1 */ BPF_JUMP(jeq, kMagicShort, 21, 0),           // LC02: accept
      /*  2 */ BPF_JUMP(jeq, kMagicLong, 0, 19),            // neither: drop
      /*  3 */ BPF_STMT(ldw, kMsgSize),                     // A = msg_size
      /*  4 */ BPF_JUMP(jgt, kLcmMaxMessageBytes, 17, 0),
      /*  5 */ BPF_STMT(BPF_MISC | BPF_TAX, 0),             // X = msg_size
      /*  6 */ BPF_STMT(ldw, kOffset),                      // A = offset
      /*  7 */ BPF_JUMP(jge_x, 0, 14, 0),                   // offset >= msg_size: drop
      /*  8 */ BPF_STMT(BPF_ALU | BPF_SUB | BPF_X, 0),      // A = offset - msg_size (mod 2^32)
      /*  9 */ BPF_STMT(BPF_ALU | BPF_NEG, 0),              // A = msg_size - offset, the room
      /* 10 */ BPF_STMT(BPF_ST, 0),                         // M[0] = room
      /* 11 */ BPF_STMT(ldh, kFrags),
      /* 12 */ BPF_STMT(BPF_MISC | BPF_TAX, 0),             // X = fragments_in_msg
      /* 13 */ BPF_STMT(ldh, kFragNo),                      // A = fragment_no
      /* 14 */ BPF_JUMP(jge_x, 0, 7, 0),                    // fragment_no >= fragments: drop
      /* 15 */ BPF_JUMP(jeq, 0, 4, 0),                      // fragment 0: to its offset check
      /* 16 */ BPF_STMT(BPF_LDX | BPF_W | BPF_MEM, 0),      // X = room
      /* 17 */ BPF_STMT(BPF_LD | BPF_W | BPF_LEN, 0),       // A = UDP header + payload
      /* 18 */ BPF_STMT(BPF_ALU | BPF_SUB | BPF_K, kUdp + kLongHeader),  // the fragment's bytes
      /* 19 */ BPF_JUMP(jgt_x, 0, 2, 3),                    // more than the room: drop, else accept
      /* 20 */ BPF_STMT(ldw, kOffset),
      /* 21 */ BPF_JUMP(jeq, 0, 1, 0),                      // fragment 0 at offset 0: accept
      /* 22 */ BPF_STMT(BPF_RET | BPF_K, 0),                // drop
      /* 23 */ BPF_STMT(BPF_RET | BPF_K, 0xffffffffu),      // accept, whole
  };
}

// The classic BPF subset program() uses, interpreted as the kernel does (loads beyond the
// packet return 0; arithmetic is unsigned 32-bit).
std::uint32_t run(const std::vector<sock_filter>& prog, const unsigned char* pkt, std::uint32_t len) {
  std::uint32_t a = 0, x = 0;
  std::array<std::uint32_t, BPF_MEMWORDS> mem{};
  for (std::size_t pc = 0; pc < prog.size(); ++pc) {
    const sock_filter& f = prog[pc];
    const auto load = [&](std::uint32_t at, std::uint32_t bytes, bool& ok) {
      ok = at <= len && bytes <= len - at;
      std::uint32_t v = 0;
      for (std::uint32_t i = 0; ok && i < bytes; ++i) v = (v << 8) | pkt[at + i];
      return v;
    };
    bool ok = true;
    switch (f.code) {
      case BPF_LD | BPF_W | BPF_ABS: a = load(f.k, 4, ok); break;
      case BPF_LD | BPF_H | BPF_ABS: a = load(f.k, 2, ok); break;
      case BPF_LD | BPF_W | BPF_LEN: a = len; break;
      case BPF_LDX | BPF_W | BPF_MEM: x = mem[f.k]; break;
      case BPF_ST: mem[f.k] = a; break;
      case BPF_MISC | BPF_TAX: x = a; break;
      case BPF_ALU | BPF_SUB | BPF_X: a -= x; break;
      case BPF_ALU | BPF_SUB | BPF_K: a -= f.k; break;
      case BPF_ALU | BPF_NEG: a = 0u - a; break;
      case BPF_JMP | BPF_JEQ | BPF_K: pc += a == f.k ? f.jt : f.jf; break;
      case BPF_JMP | BPF_JGT | BPF_K: pc += a > f.k ? f.jt : f.jf; break;
      case BPF_JMP | BPF_JGE | BPF_X: pc += a >= x ? f.jt : f.jf; break;
      case BPF_JMP | BPF_JGT | BPF_X: pc += a > x ? f.jt : f.jf; break;
      case BPF_RET | BPF_K: return f.k;
      default: return 0;  // not used by program()
    }
    if (!ok) return 0;
  }
  return 0;
}

// The port of a udpm:// URL ("udpm://239.255.76.67:7667?ttl=0"); liblcm's default 7667.
int udpmPort(const std::string& url) {
  const std::string body = url.substr(7);
  const std::size_t q = body.find('?');
  const std::string addr = body.substr(0, q);
  const std::size_t colon = addr.find(':');
  if (colon == std::string::npos) return 7667;
  return std::atoi(addr.c_str() + colon + 1);
}

}  // namespace

bool lcmDatagramPasses(const unsigned char* payload, std::size_t size) {
  if (size > 65535) return false;
  std::vector<unsigned char> pkt(kUdp + size, 0);  // a UDP header, as the kernel's filter sees it
  std::memcpy(pkt.data() + kUdp, payload, size);
  return run(program(), pkt.data(), static_cast<std::uint32_t>(pkt.size())) != 0;
}

bool guardLcmReceive(lcm::LCM& lcm, const std::string& given, std::string& error) {
  // An empty URL is liblcm's default: $LCM_DEFAULT_URL, else udpm on 239.255.76.67:7667.
  std::string url = given;
  if (url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    url = env != nullptr && *env != '\0' ? env : "udpm://239.255.76.67:7667";
  }
  if (url.rfind("udpm://", 0) != 0) return true;
  const int port = udpmPort(url);
  // liblcm makes its receive socket (and thread) lazily: for the file number, or a subscription.
  if (lcm.getFileno() < 0) {
    error = "liblcm has no receive socket";
    return false;
  }
  std::vector<sock_filter> prog = program();
  sock_fprog fprog{static_cast<unsigned short>(prog.size()), prog.data()};
  int attached = 0;
  DIR* dir = ::opendir("/proc/self/fd");
  if (dir == nullptr) {
    error = std::string("/proc/self/fd: ") + std::strerror(errno);
    return false;
  }
  while (const dirent* e = ::readdir(dir)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0') continue;
    int type = 0;
    socklen_t tl = sizeof type;
    if (::getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &tl) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in sa{};
    socklen_t sl = sizeof sa;
    if (::getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&sa), &sl) != 0 || sa.sin_family != AF_INET ||
        ntohs(sa.sin_port) != port)
      continue;
    if (::setsockopt(static_cast<int>(fd), SOL_SOCKET, SO_ATTACH_FILTER, &fprog, sizeof fprog) != 0) {
      error = std::string("SO_ATTACH_FILTER: ") + std::strerror(errno);
      ::closedir(dir);
      return false;
    }
    ++attached;
  }
  ::closedir(dir);
  if (attached == 0) {
    error = "no UDP socket bound to port " + std::to_string(port);
    return false;
  }
  return true;
}

}  // namespace gk
