// A raw SocketCAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface:
// kernel filters, error frames, kernel receive timestamps, the kernel's drop
// counter, non-blocking batched receive and non-blocking send. Every syscall's
// result and every frame's size is checked. Used by the socketcan backend, by
// stiction-plant and by the tests.
#pragma once

#include <linux/can.h>
#include <sys/socket.h>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace stiction::hal::can {

/// What open() sets up.
struct CanSocketOptions {
  std::string interface;  ///< e.g. "can0", "vcan0"; at most 15 characters
  /// Kernel receive filters (CAN_RAW_FILTER): only frames matching one of them
  /// are queued. Empty: no data frames at all.
  std::vector<can_filter> filters;
  can_err_mask_t error_mask = 0;  ///< CAN_RAW_ERR_FILTER: error classes received (0: none)
  bool timestamps = true;         ///< SO_TIMESTAMPNS: kernel receive time of each frame
  bool drop_counter = true;       ///< SO_RXQ_OVFL: the socket's count of dropped frames
  int receive_buffer = 0;         ///< SO_RCVBUF, bytes; 0: the system default
};

/// The exact-match kernel filter for one identifier (RTR frames excluded).
[[nodiscard]] can_filter exact_filter(std::uint32_t id, bool extended) noexcept;

/// One received frame.
struct RxFrame {
  can_frame frame{};
  std::int64_t realtime_ns = 0;  ///< kernel receive time, CLOCK_REALTIME (0: none came)
  bool bad_size = false;         ///< the message was not exactly one classic CAN frame (ignore it)
};

struct RxResult {
  int count = 0;            ///< frames stored in the span
  int error = 0;            ///< errno of a failed receive (0: none; EAGAIN is not an error)
  bool full = false;        ///< the span was filled: more may be queued
  bool drops_seen = false;  ///< a SO_RXQ_OVFL value came with the frames
  std::uint32_t drops = 0;  ///< that value: frames the kernel dropped so far on this socket
};

enum class TxStatus : std::uint8_t {
  kSent,
  kDropped,  ///< ENOBUFS / EAGAIN: the queue is full, the frame was not sent
  kError,    ///< any other failure (see the errno)
};
struct TxResult {
  TxStatus status = TxStatus::kSent;
  int error = 0;
};

class CanSocket {
 public:
  /// Frames taken per receive() call (one recvmmsg).
  static constexpr std::size_t kBatch = 32;

  CanSocket() = default;
  ~CanSocket() { close(); }
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  /// Create, configure and bind. False with `error` saying which step failed
  /// and why. May allocate; call at start-up only.
  bool open(const CanSocketOptions& options, std::string& error);
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  [[nodiscard]] int fd() const noexcept { return fd_; }

  /// Take up to min(out.size(), kBatch) queued frames without blocking (one
  /// recvmmsg with MSG_DONTWAIT). Never allocates.
  RxResult receive(std::span<RxFrame> out) noexcept;
  /// Send one frame without blocking (MSG_DONTWAIT). Never allocates.
  TxResult send(const can_frame& frame) noexcept;
  /// Wait until a frame is queued or `timeout_ms` passed (poll); for the
  /// non-real-time users (stiction-plant, tests). >0 readable, 0 timeout, <0 error.
  int wait_readable(int timeout_ms) noexcept;

 private:
  static constexpr std::size_t kControlBytes =
      CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;
  int fd_ = -1;
  std::array<mmsghdr, kBatch> msgs_{};
  std::array<iovec, kBatch> iov_{};
  alignas(cmsghdr) std::array<std::array<unsigned char, kControlBytes>, kBatch> control_{};
};

}  // namespace stiction::hal::can
