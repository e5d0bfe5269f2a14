// Shared helpers of the vcan tests: find the interface (or skip), a peer
// socket, frame builders.
#pragma once

#include <gtest/gtest.h>

#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <string>

#include "hal/socketcan/can_socket.hpp"

namespace stiction::test {

/// The vcan interface of the run ($VCAN_IFACE from tools/vcan-run, else vcan0).
inline std::string vcan_iface() {
  const char* e = std::getenv("VCAN_IFACE");
  return e != nullptr && *e != '\0' ? e : "vcan0";
}

/// Empty if the interface is usable, else why not.
inline std::string vcan_missing() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0)
    return std::string("no SocketCAN in this kernel (") + std::strerror(errno) +
           "): run under tools/vcan-run";
  ::close(fd);
  if (if_nametoindex(vcan_iface().c_str()) == 0)
    return "no interface " + vcan_iface() + ": run under tools/vcan-run";
  return {};
}

#define STICTION_REQUIRE_VCAN()                                      \
  do {                                                               \
    const std::string why_ = ::stiction::test::vcan_missing();       \
    if (!why_.empty()) GTEST_SKIP() << "CAN test skipped: " << why_; \
  } while (0)

inline can_frame frame(canid_t id, std::initializer_list<std::uint8_t> data) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(data.size());
  std::size_t i = 0;
  for (std::uint8_t b : data) f.data[i++] = b;
  return f;
}

/// A peer on the bus: receives the given IDs (exact), sends anything.
inline bool open_peer(hal::can::CanSocket& s, std::initializer_list<can_filter> filters,
                      can_err_mask_t errors = 0) {
  hal::can::CanSocketOptions o;
  o.interface = vcan_iface();
  o.filters.assign(filters.begin(), filters.end());
  o.error_mask = errors;
  std::string error;
  const bool ok = s.open(o, error);
  EXPECT_TRUE(ok) << error;
  return ok;
}

/// Send, retrying a full queue for up to 1 s.
inline bool send_frame(hal::can::CanSocket& s, const can_frame& f) {
  for (int i = 0; i < 1000; ++i) {
    const auto r = s.send(f);
    if (r.status == hal::can::TxStatus::kSent) return true;
    if (r.status == hal::can::TxStatus::kError) return false;
    ::usleep(1000);
  }
  return false;
}

}  // namespace stiction::test
