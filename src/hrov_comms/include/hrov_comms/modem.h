// Acoustic modem link of the virtual tether (thesis section 4.1): the interface both ends of
// the link use, and an emulator of a pair of EvoLogics S2C R 18/34 modems.
//
// ModemLink is what a gateway talks to: send() a burst packet or an instant message, poll()
// for what arrived and for the delivery notifications of what was sent. Two implementations:
//   * EmulatedModem: one end of an AcousticChannel (this file), stepped in simulation time;
//   * AtModemClient (at_modem.h): a TCP client speaking the modem's AT command subset, so a
//     real modem (or the emulator behind AtModemServer) can be attached without code changes.
//
// Emulator model (deterministic for a seed; time is passed in explicitly, simulation seconds):
//   * airtime = overhead + 8 * bytes / bit rate; burst data 8 kbit/s effective (section 4.1:
//     "up to 8 kbit/s"), instant messages <= 64 bytes at 1 kbit/s;
//   * propagation delay = range / sound speed (1500 m/s), range from the ship and vehicle
//     positions at the start of the transmission; beyond max_range_m nothing arrives;
//   * half-duplex: a modem transmits its queue one packet at a time, defers a transmission
//     while it is receiving (carrier sense), and loses whatever arrives while it transmits;
//   * seeded packet loss (Bernoulli per packet) and bit errors (independent flips at
//     bit_error_rate; the packet is delivered corrupted: the frame CRC has to catch it);
//   * blackouts: intervals [start, end) of simulation time in which every arrival is lost
//     (fault injection);
//   * loss windows (issue 19, the link as a fault kind: hrov_sim `{kind: loss, target: link}`):
//     intervals [start, end) in which the loss rate is raised to p (the larger of p and
//     packet_loss applies to an arrival that overlaps one; the same random draw, so a run
//     without one is unchanged);
//   * burst data is acknowledged by the remote modem: DELIVERED after the acknowledgement
//     is back (arrival end + ack airtime + propagation), else retransmitted up to
//     burst_retries times, then FAILED. Burst packets stream back to back; an instant message
//     is stop-and-wait and sent once (DELIVERED or FAILED). Notifications are reported in send
//     order. An instant message sent without acknowledgement (noack) is sent once; it is
//     received or not, and its sender is never notified. The acknowledgement itself is not lost and
//     takes no channel time at the sender (it only delays the receiver's own next transmission by
//     ack_s).
#pragma once
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace hrov_comms {

enum class PacketKind : uint8_t { kBurst = 0, kInstant = 1 };
const char* packetKindName(PacketKind k);  // "burst" / "instant"

struct ModemEvent {
  enum Type : uint8_t { kReceived = 0, kDelivered = 1, kFailed = 2 };
  Type type = kReceived;
  PacketKind kind = PacketKind::kBurst;
  uint32_t id = 0;            // send id for kDelivered / kFailed (as returned by send())
  std::vector<uint8_t> data;  // kReceived: the bytes as they arrived (maybe corrupted)
  double time_s = 0;          // when it happened (emulator: simulation time)
  double propagation_s = 0;   // kReceived: one-way propagation delay of that packet
  std::string reason;         // kFailed: why (lost, out_of_range, blackout, half_duplex, ...)
  bool ack = true;            // instant message: sent with flag ack (false: noack, never notified)
};

class ModemLink {
 public:
  virtual ~ModemLink() = default;
  // Queues a packet; returns its send id (> 0). Throws std::invalid_argument when it is empty
  // or longer than maxPacketBytes(kind), std::runtime_error when the link is unusable.
  virtual uint32_t send(PacketKind kind, const std::vector<uint8_t>& data) = 0;
  // An instant message without acknowledgement (AT*SENDIM flag noack): no DELIVERED or FAILED
  // ever comes for it. This default throws std::runtime_error (a link that cannot send one).
  virtual uint32_t sendUnacknowledged(const std::vector<uint8_t>& data);
  // Everything that happened up to now_s (received packets, notifications), in time order.
  virtual std::vector<ModemEvent> poll(double now_s) = 0;
  virtual size_t maxPacketBytes(PacketKind kind) const = 0;
  // Packets queued or on the air and not yet notified.
  virtual size_t pending() const = 0;
};

struct ModemConfig {
  double burst_bit_rate = 8000.0;    // bit/s, effective (section 4.1)
  double instant_bit_rate = 1000.0;  // bit/s (section 4.1)
  double burst_overhead_s = 0.05;    // preamble + synchronisation per burst packet
  double instant_overhead_s = 0.05;
  double ack_s = 0.05;  // airtime of the remote modem's acknowledgement
  double sound_speed_m_s = 1500.0;
  double max_range_m = 3500.0;    // S2C R 18/34 specification
  size_t max_burst_bytes = 1024;  // kBurstPacketBytes
  size_t max_instant_bytes = 64;  // kInstantPacketBytes
  int burst_retries = 2;          // retransmissions of a lost burst packet
  double retry_backoff_s = 0.5;   // a retransmission waits U(0, this) after the ack timeout
  double packet_loss = 0.0;       // probability a packet is lost, per attempt
  double bit_error_rate = 0.0;    // per bit of a delivered packet
  size_t max_queue = 64;          // packets queued per modem; send() beyond throws
  uint64_t seed = 1;
  std::vector<std::pair<double, double>> blackouts;  // [start, end) simulation seconds
  // Throws std::invalid_argument naming the bad member.
  void validate() const;
  // Airtime of a packet of n bytes.
  double airtime(PacketKind kind, size_t n) const;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;  // NED, metres
};

// Link statistics of one modem end.
struct ModemCounters {
  uint64_t sent_packets = 0, sent_bytes = 0, transmissions = 0;  // transmissions include retries
  uint64_t delivered = 0, failed = 0;
  uint64_t received_packets = 0, received_bytes = 0, corrupted = 0;
  uint64_t lost_random = 0, lost_range = 0, lost_blackout = 0,
           lost_half_duplex = 0;  // arrivals at this end
  double airtime_s = 0;           // time spent transmitting
};

// Two modems (end 0 = topside/ship, end 1 = vehicle) and the water between them.
class AcousticChannel {
 public:
  explicit AcousticChannel(ModemConfig config = {});
  const ModemConfig& config() const { return config_; }

  void setPositions(const Vec3& ship, const Vec3& vehicle);
  double range() const;
  // Adds a blackout [start, end) (simulation seconds).
  void addBlackout(double start_s, double end_s);
  // Raises the loss rate to p in [start, end) (end may be +inf: permanent). Throws
  // std::invalid_argument on a NaN, end <= start or p outside [0, 1].
  void addLossWindow(double start_s, double end_s, double p);

  // Queues a packet at end `from` at the channel's current time; returns its send id.
  // ack = false (instant messages only): sent once without acknowledgement; the receiver sends
  // no acknowledgement and the sender gets no notification (it is not stop-and-wait either).
  uint32_t send(int from, PacketKind kind, const std::vector<uint8_t>& data, bool ack = true);
  // Runs the channel up to now_s (never backwards: an earlier time is ignored).
  void advance(double now_s);
  // Events of end e up to the current time, removed from the channel.
  std::vector<ModemEvent> take(int end);
  double now() const { return now_; }
  size_t pending(int end) const;
  const ModemCounters& counters(int end) const { return ends_[check(end)].counters; }

 private:
  struct Packet {
    uint32_t id = 0;
    PacketKind kind = PacketKind::kBurst;
    std::vector<uint8_t> data;
    double ready_s = 0;
    int attempts = 0;
    bool ack = true;
  };
  struct InFlight {
    int from = 0;
    Packet packet;
    double tx_start = 0, tx_end = 0, arr_start = 0, arr_end = 0, delay = 0;
    bool in_range = true;
  };
  struct Notice {
    double time_s;
    int end;
    ModemEvent ev;
  };
  struct End {
    std::deque<Packet> queue;
    double tx_free = 0;                                 // transmitting until then
    std::vector<std::pair<double, double>> tx_history;  // recent transmission intervals
    std::vector<ModemEvent> out;
    ModemCounters counters;
    size_t unresolved = 0;                    // queued + on the air, not notified
    bool awaiting = false;                    // an instant message is not yet notified
    std::deque<uint32_t> order;               // unresolved send ids, in send order
    std::map<uint32_t, ModemEvent> resolved;  // notifications held for order
  };
  static int check(int end);
  double earliestStart(int e) const;
  bool inBlackout(double a, double b) const;
  double lossRate(double a, double b) const;
  void startTransmission(int e, double t);
  void completeArrival(size_t idx);
  void corrupt(std::vector<uint8_t>& d);

  ModemConfig config_;
  std::mt19937_64 rng_;
  Vec3 ship_, vehicle_;
  double now_ = 0;
  uint32_t next_id_ = 1;
  End ends_[2];
  std::vector<InFlight> flights_;
  std::vector<Notice> notices_;
  struct LossWindow {
    double start, end, p;
  };
  std::vector<LossWindow> loss_windows_;
};

// One end of an AcousticChannel as a ModemLink. poll(now) advances the (shared) channel.
class EmulatedModem : public ModemLink {
 public:
  EmulatedModem(std::shared_ptr<AcousticChannel> channel, int end)
      : channel_(std::move(channel)), end_(end) {}
  uint32_t send(PacketKind kind, const std::vector<uint8_t>& data) override {
    return channel_->send(end_, kind, data);
  }
  uint32_t sendUnacknowledged(const std::vector<uint8_t>& data) override {
    return channel_->send(end_, PacketKind::kInstant, data, false);
  }
  std::vector<ModemEvent> poll(double now_s) override {
    channel_->advance(now_s);
    return channel_->take(end_);
  }
  size_t maxPacketBytes(PacketKind kind) const override {
    return kind == PacketKind::kBurst ? channel_->config().max_burst_bytes
                                      : channel_->config().max_instant_bytes;
  }
  size_t pending() const override { return channel_->pending(end_); }
  int end() const { return end_; }
  AcousticChannel& channel() { return *channel_; }

 private:
  std::shared_ptr<AcousticChannel> channel_;
  int end_;
};

}  // namespace hrov_comms
