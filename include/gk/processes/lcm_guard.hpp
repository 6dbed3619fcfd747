#pragma once
/// A kernel filter in front of liblcm's UDP multicast receive socket (issue 18 item 1).
///
/// liblcm 1.3.1 (Debian 12) checks a fragment with `fragment_offset + frag_size >
/// data_size` in 32 bits: an LC03 fragment whose offset is near 2^32 wraps past the check
/// and its memcpy writes far outside the message buffer, so that one datagram on the group
/// kills every process listening on it with SIGSEGV. The filter, a classic BPF program
/// attached with SO_ATTACH_FILTER, lets through only datagrams that are LCM's (LC02 short
/// messages, LC03 fragments) and drops every fragment whose offset, size or numbering
/// cannot belong to its message, before liblcm reads them. What passes is what a correct
/// publisher sends.
#include <string>

#include <lcm/lcm-cpp.hpp>

namespace gk {

/// Largest message a fragment may announce: liblcm's LCM_MAX_MESSAGE_SIZE (256 MiB).
inline constexpr unsigned kLcmMaxMessageBytes = 1u << 28;

/// Attaches the filter to `lcm`'s receive socket if its `url` is udpm:// (an empty one is
/// liblcm's default, $LCM_DEFAULT_URL or udpm; attaching creates
/// the socket, and liblcm's receive thread, now rather than at the first subscription).
/// Returns true, or false with the reason in `error` (no socket found, a system call
/// refused). Other providers (memq://, file://) need no filter: true, nothing done.
bool guardLcmReceive(lcm::LCM& lcm, const std::string& url, std::string& error);

/// The filter's verdict on one UDP payload of `size` bytes, as the kernel runs it (the
/// same program, interpreted here for the tests): true if it passes.
bool lcmDatagramPasses(const unsigned char* payload, std::size_t size);

}  // namespace gk
