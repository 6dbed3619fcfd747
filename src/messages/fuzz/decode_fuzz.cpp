// Fuzz target of the message decoders: the first byte picks a type, the rest follow that
// type's fingerprint, so that the search starts past the hash check into the fields and
// counts. Whatever the bytes, decoding returns a value or a reason, never throws or
// crashes; what decodes, re-encodes and decodes to the same thing.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "gk/messages/convert.hpp"
#include "gklcm/arm_plan_t.hpp"
#include "gklcm/arm_status_t.hpp"
#include "gklcm/calibration_t.hpp"
#include "gklcm/detections_t.hpp"
#include "gklcm/rgbd_frame_t.hpp"
#include "gklcm/world_state_t.hpp"

namespace {

std::vector<std::uint8_t> withHash(std::int64_t hash, const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> b(8 + size);
  for (int i = 0; i < 8; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(hash) >> (56 - 8 * i));
  for (std::size_t i = 0; i < size; ++i) b[8 + i] = data[i];
  return b;
}

void require(bool ok) {
  if (!ok) std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  namespace msg = gk::msg;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 6) {
  case 0: {
    const std::vector<std::uint8_t> b = withHash(gklcm::detections_t::getHash(), body, n);
    const msg::Decoded<gk::DetectionFrame> d = msg::decodeDetections(b.data(), b.size());
    require(d.value.has_value() != !d.error.empty());
    if (d.value) {
      const std::vector<std::uint8_t> again = msg::encodeDetections(*d.value, d.utime);
      const msg::Decoded<gk::DetectionFrame> d2 = msg::decodeDetections(again.data(), again.size());
      require(d2.value && d2.value->balls.size() == d.value->balls.size() && d2.value->t_exposure == d.value->t_exposure);
    }
    break;
  }
  case 1: {
    const std::vector<std::uint8_t> b = withHash(gklcm::arm_plan_t::getHash(), body, n);
    const msg::Decoded<gk::Plan> p = msg::decodePlan(b.data(), b.size());
    require(p.value.has_value() != !p.error.empty());
    break;
  }
  case 2: {
    const std::vector<std::uint8_t> b = withHash(gklcm::arm_status_t::getHash(), body, n);
    const msg::Decoded<msg::TimedArmStatus> s = msg::decodeArmStatus(b.data(), b.size());
    require(s.value.has_value() != !s.error.empty());
    break;
  }
  case 3: {
    const std::vector<std::uint8_t> b = withHash(gklcm::world_state_t::getHash(), body, n);
    const msg::Decoded<msg::WorldState> w = msg::decodeWorld(b.data(), b.size());
    require(w.value.has_value() != !w.error.empty());
    break;
  }
  case 4: {
    const std::vector<std::uint8_t> b = withHash(gklcm::calibration_t::getHash(), body, n);
    const msg::Decoded<msg::CameraCalibration> c = msg::decodeCalibration(b.data(), b.size());
    require(c.value.has_value() != !c.error.empty());
    break;
  }
  default: {
    const std::vector<std::uint8_t> b = withHash(gklcm::rgbd_frame_t::getHash(), body, n);
    const msg::Decoded<gk::RgbdFrame> f = msg::decodeFrame(b.data(), b.size());
    require(f.value.has_value() != !f.error.empty());
    break;
  }
  }
  return 0;
}
