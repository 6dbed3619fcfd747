#pragma once
/// Subscribing a member function to an LCM channel through LCM's C API, and a receive loop
/// that drains the queue. LCM's C++ wrapper keeps each subscription as an object of a class
/// template it casts back from void*, which UBSan's vptr check rejects; the C API with our
/// own (non-polymorphic) object as user data has no such cast.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <string>

#include <lcm/lcm-cpp.hpp>
#include <lcm/lcm.h>

namespace gk {

/// A channel subscription, unsubscribed when it goes.
class LcmSubscription {
public:
  LcmSubscription() = default;
  LcmSubscription(lcm_t* lcm, lcm_subscription_t* sub) : lcm_(lcm), sub_(sub) {}
  ~LcmSubscription() {
    if (lcm_ && sub_) lcm_unsubscribe(lcm_, sub_);
  }
  LcmSubscription(LcmSubscription&& o) noexcept : lcm_(o.lcm_), sub_(o.sub_) { o.sub_ = nullptr; }
  LcmSubscription& operator=(LcmSubscription&& o) noexcept {
    std::swap(lcm_, o.lcm_);
    std::swap(sub_, o.sub_);
    return *this;
  }
  LcmSubscription(const LcmSubscription&) = delete;
  LcmSubscription& operator=(const LcmSubscription&) = delete;

private:
  lcm_t* lcm_ = nullptr;
  lcm_subscription_t* sub_ = nullptr;
};

/// Messages a subscription holds while its process is busy, beyond which LCM drops the
/// oldest (its own default is 30: under load, or a sanitizer build, 200 Hz arm status
/// overflows that and takes detections with it).
inline constexpr int kLcmQueueMessages = 1000;

/// Calls (obj->*Method)(data, size, channel) for every message on `channel`, holding up to
/// `queue` of them while the process is busy.
template <class T, void (T::*Method)(const void*, std::size_t, const std::string&)>
LcmSubscription subscribeLcm(lcm::LCM& lcm, const char* channel, T* obj, int queue = kLcmQueueMessages) {
  lcm_t* c = lcm.getUnderlyingLCM();
  lcm_subscription_t* sub = lcm_subscribe(
      c, channel,
      [](const lcm_recv_buf_t* rb, const char* ch, void* user) {
        (static_cast<T*>(user)->*Method)(rb->data, static_cast<std::size_t>(rb->data_size), std::string(ch));
      },
      obj);
  if (sub) lcm_subscription_set_queue_capacity(sub, queue);
  return {c, sub};
}

/// Waits up to `timeout` seconds for a message, then handles whatever else is queued (a
/// udpm socket hears every channel of its group, own publications included, and each
/// handle takes one message). False if LCM failed; a signal ending the wait is not a failure.
inline bool spinLcm(lcm::LCM& lcm, double timeout) {
  errno = 0;
  int rc = lcm.handleTimeout(static_cast<int>(std::lround(std::max(0.0, timeout) * 1000.0)));
  for (int k = 0; rc > 0 && k < 10000; ++k) rc = lcm.handleTimeout(0);
  return rc >= 0 || errno == EINTR;
}

} // namespace gk
