#pragma once
// Evidence of what crosses a network link, for the DDS-Security tests:
//  * PacketCapture: every IPv4 packet on one interface of a network namespace
//    (an AF_PACKET socket opened from a thread that joined the namespace; no
//    tcpdump needed), kept as the bytes after the IP header;
//  * findPoseBytes: where a pose (x, y, z as three consecutive doubles, the
//    CDR of geometry_msgs/Point in nav_msgs/Odometry) occurs in a byte buffer;
//  * cdrString: a string as CDR serializes it (uint32 length with the NUL, little
//    endian, the characters, NUL), e.g. the odometry's header.frame_id "world".
#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <future>
#include <string>
#include <thread>
#include <vector>

namespace lmsckf::test::security {

class PacketCapture {
 public:
  ~PacketCapture() { stop(); }
  /// Opens the capture on `dev` in namespace `ns` (ip netns name); returns ""
  /// once packets are being captured, else why not.
  std::string start(const std::string& ns, const std::string& dev) {
    stop_fd_ = eventfd(0, EFD_CLOEXEC);
    std::promise<std::string> opened;
    std::future<std::string> result = opened.get_future();
    thread_ = std::thread([this, ns, dev, &opened] { run(ns, dev, opened); });
    const std::string why = result.get();
    if (!why.empty()) stop();
    return why;
  }
  /// Ends the capture (idempotent).
  void stop() {
    if (thread_.joinable()) {
      const uint64_t one = 1;
      if (write(stop_fd_, &one, sizeof one) < 0) {
      }
      thread_.join();
    }
    if (stop_fd_ >= 0) close(stop_fd_);
    stop_fd_ = -1;
  }
  /// IPv4 payloads (UDP header + data, or later fragments), concatenated. Read after stop().
  const std::vector<unsigned char>& bytes() const { return bytes_; }
  size_t packets() const { return packets_; }
  size_t udpPackets() const { return udp_packets_; }

 private:
  void run(const std::string& ns, const std::string& dev, std::promise<std::string>& opened) {
    const int nsfd = open(("/var/run/netns/" + ns).c_str(), O_RDONLY | O_CLOEXEC);
    if (nsfd < 0 || setns(nsfd, CLONE_NEWNET) != 0) {  // this thread only
      opened.set_value("cannot enter network namespace " + ns + ": " + std::strerror(errno));
      if (nsfd >= 0) close(nsfd);
      return;
    }
    close(nsfd);
    const int s = socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    const int buf = 64 << 20;
    setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &buf, sizeof buf);
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex(dev.c_str()));
    if (s < 0 || addr.sll_ifindex == 0 || bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      opened.set_value("cannot capture on " + dev + " in " + ns + ": " + std::strerror(errno));
      if (s >= 0) close(s);
      return;
    }
    opened.set_value("");
    std::vector<unsigned char> pkt(1 << 16);
    for (;;) {
      pollfd fds[2] = {{s, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
      if (poll(fds, 2, -1) < 0 && errno != EINTR) break;
      if (fds[0].revents & POLLIN) {
        // Drain what is queued before looking at the stop event again.
        for (;;) {
          const ssize_t n = recv(s, pkt.data(), pkt.size(), MSG_DONTWAIT);
          if (n <= 0) break;
          keep(pkt.data(), static_cast<size_t>(n));
        }
      }
      if (fds[1].revents & POLLIN) break;
    }
    close(s);
  }
  void keep(const unsigned char* p, size_t n) {
    ++packets_;
    if (n < 14 + 20 || p[12] != 0x08 || p[13] != 0x00) return;  // Ethernet + IPv4 only
    const size_t ihl = static_cast<size_t>(p[14] & 0x0f) * 4;
    if (n < 14 + ihl) return;
    if (p[14 + 9] == 17) ++udp_packets_;
    bytes_.insert(bytes_.end(), p + 14 + ihl, p + n);
  }

  int stop_fd_ = -1;
  std::thread thread_;
  std::vector<unsigned char> bytes_;
  size_t packets_ = 0, udp_packets_ = 0;
};

/// Positions (x, y, z) of poses to look for; |component| <= `min_abs` are
/// skipped as too common (zeros, padding) to be evidence.
inline std::vector<std::array<double, 3>> distinctivePositions(const std::vector<std::array<double, 3>>& all,
                                                               double min_abs = 1e-6) {
  std::vector<std::array<double, 3>> out;
  for (const auto& p : all)
    if (std::fabs(p[0]) > min_abs && std::fabs(p[1]) > min_abs && std::fabs(p[2]) > min_abs) out.push_back(p);
  return out;
}

/// Offsets in `bytes` (any alignment) where three consecutive little-endian
/// doubles equal one of `positions` to within `tol` (TUM files keep 9 decimals).
inline std::vector<size_t> findPoseBytes(const std::vector<unsigned char>& bytes,
                                         std::vector<std::array<double, 3>> positions, double tol = 1e-9) {
  std::sort(positions.begin(), positions.end());
  std::vector<size_t> hits;
  if (positions.empty() || bytes.size() < 24) return hits;
  for (size_t i = 0; i + 24 <= bytes.size(); ++i) {
    double x;
    std::memcpy(&x, bytes.data() + i, 8);
    if (!(x >= positions.front()[0] - tol && x <= positions.back()[0] + tol)) continue;
    auto it =
        std::lower_bound(positions.begin(), positions.end(), std::array<double, 3>{x - tol, -INFINITY, -INFINITY});
    for (; it != positions.end() && (*it)[0] <= x + tol; ++it) {
      double y, z;
      std::memcpy(&y, bytes.data() + i + 8, 8);
      std::memcpy(&z, bytes.data() + i + 16, 8);
      if (std::fabs(y - (*it)[1]) <= tol && std::fabs(z - (*it)[2]) <= tol) {
        hits.push_back(i);
        break;
      }
    }
  }
  return hits;
}

inline std::vector<unsigned char> cdrString(const std::string& s) {
  const uint32_t n = static_cast<uint32_t>(s.size() + 1);
  std::vector<unsigned char> out;
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<unsigned char>(n >> shift));
  for (char c : s) out.push_back(static_cast<unsigned char>(c));
  out.push_back(0);
  return out;
}

inline bool contains(const std::vector<unsigned char>& bytes, const std::vector<unsigned char>& pattern) {
  return std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end()) != bytes.end();
}

}  // namespace lmsckf::test::security
