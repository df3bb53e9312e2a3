// lossy_link: a lossy, delaying IP link between two network namespaces,
// for kernels without sch_netem (tc's netem qdisc).
//
// It makes two tun devices (layer 3, no packet information) and forwards
// every IP packet read from one into the other: each packet is dropped
// with probability --loss, independently per packet and per direction,
// from a generator seeded by --seed, and otherwise written --delay-ms
// after it was read (a constant delay keeps the order). The caller moves
// each device into its namespace and gives it an address (ip link set DEV
// netns NS; ip -n NS addr add ...): the open file descriptors stay bound
// to the devices. Stops on SIGINT or SIGTERM and prints, per direction,
// the packets read, dropped and delivered.
//
//   lossy_link --dev-a spla --dev-b splb --loss 0.2 --delay-ms 50 --seed 1
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnSignal(int) { g_stop = 1; }

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "lossy_link: %s: %s\n", what.c_str(), std::strerror(errno));
  std::exit(1);
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int OpenTun(const std::string& name) {
  const int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) Die("open /dev/net/tun");
  ifreq ifr{};
  ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
  if (name.size() >= IFNAMSIZ) {
    errno = ENAMETOOLONG;
    Die("device name '" + name + "'");
  }
  std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, TUNSETIFF, &ifr) < 0) Die("TUNSETIFF " + name);
  return fd;
}

struct Packet {
  std::int64_t due_ns;
  std::vector<unsigned char> bytes;
};

/// One direction: packets read from `from`, held until due, written to `to`.
struct Direction {
  const char* name;
  int from;
  int to;
  std::deque<Packet> queue;
  std::uint64_t read = 0, dropped = 0, delivered = 0, write_failed = 0;
};

struct Options {
  std::string dev_a, dev_b;
  double loss = 0.0;
  double delay_ms = 0.0;
  std::uint64_t seed = 1;
};

void Usage() {
  std::fprintf(stderr,
               "usage: lossy_link --dev-a NAME --dev-b NAME [--loss P] [--delay-ms D] "
               "[--seed S]\n"
               "  P in [0, 1): probability of dropping each packet (default 0)\n"
               "  D >= 0: delay of every delivered packet [ms] (default 0)\n");
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage();
    const char* value = argv[++i];
    char* end = nullptr;
    if (flag == "--dev-a") {
      o.dev_a = value;
    } else if (flag == "--dev-b") {
      o.dev_b = value;
    } else if (flag == "--loss") {
      o.loss = std::strtod(value, &end);
      if (*end != '\0' || !(o.loss >= 0.0 && o.loss < 1.0)) {
        std::fprintf(stderr, "lossy_link: --loss %s: must be a number in [0, 1)\n", value);
        std::exit(2);
      }
    } else if (flag == "--delay-ms") {
      o.delay_ms = std::strtod(value, &end);
      if (*end != '\0' || !(o.delay_ms >= 0.0 && o.delay_ms <= 10'000.0)) {
        std::fprintf(stderr, "lossy_link: --delay-ms %s: must be a number in [0, 10000]\n", value);
        std::exit(2);
      }
    } else if (flag == "--seed") {
      o.seed = std::strtoull(value, &end, 10);
      if (*end != '\0') {
        std::fprintf(stderr, "lossy_link: --seed %s: must be a non-negative integer\n", value);
        std::exit(2);
      }
    } else {
      Usage();
    }
  }
  if (o.dev_a.empty() || o.dev_b.empty()) Usage();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const int a = OpenTun(o.dev_a);
  const int b = OpenTun(o.dev_b);
  Direction dirs[2] = {{"a->b", a, b, {}}, {"b->a", b, a, {}}};
  std::mt19937_64 rng(o.seed);
  std::bernoulli_distribution drop(o.loss);
  const auto delay_ns = static_cast<std::int64_t>(o.delay_ms * 1e6);
  std::printf("ready: %s <-> %s, loss %.3f, delay %.1f ms, seed %llu\n", o.dev_a.c_str(),
              o.dev_b.c_str(), o.loss, o.delay_ms, static_cast<unsigned long long>(o.seed));
  std::fflush(stdout);

  std::vector<unsigned char> buffer(65536);
  while (g_stop == 0) {
    const std::int64_t now = NowNs();
    int timeout_ms = 100;
    for (Direction& d : dirs) {
      while (!d.queue.empty() && d.queue.front().due_ns <= now) {
        const Packet& p = d.queue.front();
        // A full device queue on the far side drops the packet, as a link would.
        if (write(d.to, p.bytes.data(), p.bytes.size()) == static_cast<ssize_t>(p.bytes.size())) {
          ++d.delivered;
        } else {
          ++d.write_failed;
        }
        d.queue.pop_front();
      }
      if (!d.queue.empty()) {
        const std::int64_t wait = (d.queue.front().due_ns - now + 999'999) / 1'000'000;
        timeout_ms = std::min<int>(timeout_ms, static_cast<int>(wait));
      }
    }
    pollfd fds[2] = {{a, POLLIN, 0}, {b, POLLIN, 0}};
    if (poll(fds, 2, timeout_ms) < 0) {
      if (errno == EINTR) continue;
      Die("poll");
    }
    for (int i = 0; i < 2; ++i) {
      if ((fds[i].revents & POLLIN) == 0) continue;
      Direction& d = dirs[i];
      for (;;) {
        const ssize_t n = read(d.from, buffer.data(), buffer.size());
        if (n <= 0) break;  // EAGAIN: drained
        ++d.read;
        if (drop(rng)) {
          ++d.dropped;
          continue;
        }
        d.queue.push_back({NowNs() + delay_ns, {buffer.begin(), buffer.begin() + n}});
      }
    }
  }
  for (const Direction& d : dirs) {
    std::printf("%s: read %llu, dropped %llu (%.1f %%), delivered %llu, write failed %llu\n",
                d.name, static_cast<unsigned long long>(d.read),
                static_cast<unsigned long long>(d.dropped),
                d.read ? 100.0 * static_cast<double>(d.dropped) / static_cast<double>(d.read) : 0.0,
                static_cast<unsigned long long>(d.delivered),
                static_cast<unsigned long long>(d.write_failed));
  }
  return 0;
}
