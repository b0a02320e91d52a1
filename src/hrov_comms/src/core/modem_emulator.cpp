// Emulator of a pair of EvoLogics S2C R 18/34 modems (thesis section 4.1); model in modem.h.
#include "hrov_comms/modem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hrov_comms {

const char* packetKindName(PacketKind k) { return k == PacketKind::kBurst ? "burst" : "instant"; }

uint32_t ModemLink::sendUnacknowledged(const std::vector<uint8_t>&) {
  throw std::runtime_error("this modem link cannot send instant messages without acknowledgement");
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ModemConfig: " + what);
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void ModemConfig::validate() const {
  require(std::isfinite(burst_bit_rate) && burst_bit_rate > 0, "burst_bit_rate must be > 0");
  require(std::isfinite(instant_bit_rate) && instant_bit_rate > 0, "instant_bit_rate must be > 0");
  require(std::isfinite(burst_overhead_s) && burst_overhead_s >= 0,
          "burst_overhead_s must be >= 0");
  require(std::isfinite(instant_overhead_s) && instant_overhead_s >= 0,
          "instant_overhead_s must be >= 0");
  require(std::isfinite(ack_s) && ack_s >= 0, "ack_s must be >= 0");
  require(std::isfinite(sound_speed_m_s) && sound_speed_m_s > 0, "sound_speed_m_s must be > 0");
  require(max_range_m > 0, "max_range_m must be > 0");
  require(max_burst_bytes > 0, "max_burst_bytes must be > 0");
  require(max_instant_bytes > 0 && max_instant_bytes <= 64,
          "max_instant_bytes must be in 1..64 (S2C instant messages)");
  require(burst_retries >= 0 && burst_retries <= 100, "burst_retries must be in 0..100");
  require(packet_loss >= 0 && packet_loss <= 1, "packet_loss must be in [0, 1]");
  require(bit_error_rate >= 0 && bit_error_rate <= 1, "bit_error_rate must be in [0, 1]");
  require(max_queue > 0, "max_queue must be > 0");
  require(std::isfinite(retry_backoff_s) && retry_backoff_s >= 0, "retry_backoff_s must be >= 0");
  for (const auto& b : blackouts)
    require(std::isfinite(b.first) && std::isfinite(b.second) && b.second > b.first,
            "blackouts must be [start, end] with end > start");
}

double ModemConfig::airtime(PacketKind kind, size_t n) const {
  return kind == PacketKind::kBurst ? burst_overhead_s + 8.0 * n / burst_bit_rate
                                    : instant_overhead_s + 8.0 * n / instant_bit_rate;
}

AcousticChannel::AcousticChannel(ModemConfig config) : config_(std::move(config)) {
  config_.validate();
  rng_.seed(config_.seed);
}

int AcousticChannel::check(int end) {
  if (end != 0 && end != 1)
    throw std::invalid_argument("AcousticChannel: end must be 0 (topside) or 1 (vehicle)");
  return end;
}

void AcousticChannel::setPositions(const Vec3& ship, const Vec3& vehicle) {
  for (double v : {ship.x, ship.y, ship.z, vehicle.x, vehicle.y, vehicle.z})
    if (!std::isfinite(v))
      throw std::invalid_argument("AcousticChannel::setPositions: non-finite position");
  ship_ = ship;
  vehicle_ = vehicle;
}

double AcousticChannel::range() const {
  return std::sqrt((ship_.x - vehicle_.x) * (ship_.x - vehicle_.x) +
                   (ship_.y - vehicle_.y) * (ship_.y - vehicle_.y) +
                   (ship_.z - vehicle_.z) * (ship_.z - vehicle_.z));
}

void AcousticChannel::addBlackout(double start_s, double end_s) {
  if (!(std::isfinite(start_s) && std::isfinite(end_s) && end_s > start_s))
    throw std::invalid_argument("AcousticChannel::addBlackout: need finite start < end");
  config_.blackouts.emplace_back(start_s, end_s);
}

void AcousticChannel::addLossWindow(double start_s, double end_s, double p) {
  if (!(std::isfinite(start_s) && !std::isnan(end_s) && end_s > start_s))
    throw std::invalid_argument(
        "AcousticChannel::addLossWindow: need a finite start < end (end may be +inf)");
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("AcousticChannel::addLossWindow: loss rate " + std::to_string(p) +
                                " outside [0, 1]");
  loss_windows_.push_back({start_s, end_s, p});
}

double AcousticChannel::lossRate(double a, double b) const {
  double p = config_.packet_loss;
  for (const LossWindow& w : loss_windows_)
    if (w.start < b && w.end > a) p = std::max(p, w.p);
  return p;
}

uint32_t AcousticChannel::send(int from, PacketKind kind, const std::vector<uint8_t>& data,
                               bool ack) {
  End& e = ends_[check(from)];
  if (!ack && kind != PacketKind::kInstant)
    throw std::invalid_argument("modem send: only instant messages can go without acknowledgement");
  const size_t limit =
      kind == PacketKind::kBurst ? config_.max_burst_bytes : config_.max_instant_bytes;
  if (data.empty()) throw std::invalid_argument("modem send: empty packet");
  if (data.size() > limit)
    throw std::invalid_argument(std::string("modem send: ") + packetKindName(kind) + " packet of " +
                                std::to_string(data.size()) + " bytes exceeds " +
                                std::to_string(limit));
  if (e.queue.size() >= config_.max_queue)
    throw std::runtime_error("modem send: queue full (" + std::to_string(config_.max_queue) +
                             " packets)");
  Packet p;
  p.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  p.kind = kind;
  p.ack = ack;
  p.data = data;
  p.ready_s = now_;
  e.order.push_back(p.id);
  e.queue.push_back(std::move(p));
  ++e.unresolved;
  ++e.counters.sent_packets;
  e.counters.sent_bytes += data.size();
  return e.queue.back().id;
}

size_t AcousticChannel::pending(int end) const { return ends_[check(end)].unresolved; }

bool AcousticChannel::inBlackout(double a, double b) const {
  for (const auto& bo : config_.blackouts)
    if (bo.first < b && bo.second > a) return true;
  return false;
}

double AcousticChannel::earliestStart(int e) const {
  const End& en = ends_[e];
  if (en.queue.empty() || en.awaiting) return kInf;
  double ts = std::max(en.queue.front().ready_s, en.tx_free);
  // Carrier sense: defer while a packet from the other end is arriving here.
  for (bool moved = true; moved;) {
    moved = false;
    for (const InFlight& f : flights_)
      if (f.from != e && f.in_range && f.arr_start <= ts && ts < f.arr_end) {
        ts = f.arr_end;
        moved = true;
      }
  }
  return ts;
}

void AcousticChannel::startTransmission(int e, double t) {
  End& en = ends_[e];
  InFlight f;
  f.from = e;
  f.packet = std::move(en.queue.front());
  en.queue.pop_front();
  ++f.packet.attempts;
  const double air = config_.airtime(f.packet.kind, f.packet.data.size());
  const double r = range();
  f.in_range = r <= config_.max_range_m;
  f.delay = r / config_.sound_speed_m_s;  // propagation delay = range / c (section 4.1)
  f.tx_start = t;
  f.tx_end = t + air;
  f.arr_start = t + f.delay;
  f.arr_end = f.tx_end + f.delay;
  en.tx_free = f.tx_end;
  // Instant messages are stop-and-wait; burst packets stream back to back (the modem buffers
  // burst data and acknowledges each packet while the next one is on the air).
  en.awaiting = f.packet.kind == PacketKind::kInstant && f.packet.ack;
  en.tx_history.emplace_back(f.tx_start, f.tx_end);
  ++en.counters.transmissions;
  en.counters.airtime_s += air;
  flights_.push_back(std::move(f));
}

void AcousticChannel::corrupt(std::vector<uint8_t>& d) {
  const double ber = config_.bit_error_rate;
  if (ber <= 0) return;
  const uint64_t nbits = 8ull * d.size();
  if (ber >= 1) {
    for (auto& b : d) b = static_cast<uint8_t>(~b);
    return;
  }
  std::geometric_distribution<uint64_t> gap(ber);  // independent flips: gaps are geometric
  for (uint64_t pos = gap(rng_); pos < nbits; pos += 1 + gap(rng_))
    d[pos / 8] ^= static_cast<uint8_t>(1u << (pos % 8));
}

void AcousticChannel::completeArrival(size_t idx) {
  InFlight f = std::move(flights_[idx]);
  flights_.erase(flights_.begin() + static_cast<long>(idx));
  const int r = 1 - f.from;
  End& rx = ends_[r];
  End& tx = ends_[f.from];
  const double u =
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_);  // always drawn: stable sequence
  std::string why;
  if (!f.in_range) {
    why = "out_of_range";
    ++rx.counters.lost_range;
  } else if (inBlackout(f.arr_start, f.arr_end)) {
    why = "blackout";
    ++rx.counters.lost_blackout;
  } else {
    bool overlap = false;
    for (const auto& iv : rx.tx_history)
      if (iv.first < f.arr_end && iv.second > f.arr_start) overlap = true;
    if (overlap) {
      why = "half_duplex";
      ++rx.counters.lost_half_duplex;
    } else if (u < lossRate(f.arr_start, f.arr_end)) {
      why = "lost";
      ++rx.counters.lost_random;
    }
  }
  const double t_ack = f.arr_end + config_.ack_s + f.delay;
  if (why.empty()) {
    ModemEvent ev;
    ev.type = ModemEvent::kReceived;
    ev.kind = f.packet.kind;
    ev.data = f.packet.data;
    const std::vector<uint8_t> before = ev.data;
    corrupt(ev.data);
    if (ev.data != before) ++rx.counters.corrupted;
    ev.time_s = f.arr_end;
    ev.propagation_s = f.delay;
    ev.ack = f.packet.ack;
    ++rx.counters.received_packets;
    rx.counters.received_bytes += ev.data.size();
    rx.out.push_back(std::move(ev));
    ModemEvent n;
    n.type = ModemEvent::kDelivered;
    n.kind = f.packet.kind;
    n.id = f.packet.id;
    n.ack = f.packet.ack;
    if (!f.packet.ack) {  // noack: no acknowledgement on the air; resolved (silently) on arrival
      n.time_s = f.arr_end;
      notices_.push_back({f.arr_end, f.from, std::move(n)});
      return;
    }
    rx.tx_free =
        std::max(rx.tx_free, f.arr_end + config_.ack_s);  // the receiver sends the acknowledgement
    n.time_s = t_ack;
    notices_.push_back({t_ack, f.from, std::move(n)});
    return;
  }
  if (f.packet.kind == PacketKind::kBurst && f.packet.attempts <= config_.burst_retries) {
    // acknowledgement timeout, then retransmit after a seeded random backoff (so that two
    // modems that collided do not collide again)
    f.packet.ready_s =
        t_ack + std::uniform_real_distribution<double>(0.0, config_.retry_backoff_s)(rng_);
    tx.queue.push_front(std::move(f.packet));
    tx.awaiting = false;
    return;
  }
  ModemEvent n;
  n.type = ModemEvent::kFailed;
  n.kind = f.packet.kind;
  n.id = f.packet.id;
  n.reason = why;
  n.ack = f.packet.ack;
  const double t_n =
      f.packet.ack ? t_ack : f.arr_end;  // noack: nobody waits for an acknowledgement
  n.time_s = t_n;
  notices_.push_back({t_n, f.from, std::move(n)});
}

void AcousticChannel::advance(double t) {
  if (!(t >= now_)) return;  // also ignores NaN
  for (;;) {
    double best = kInf;
    int type = -1, who = -1;
    size_t idx = 0;
    auto consider = [&](double time, int ty, size_t i, int w) {
      if (time > t) return;
      if (time < best || (time == best && ty < type)) {
        best = time;
        type = ty;
        idx = i;
        who = w;
      }
    };
    for (size_t i = 0; i < flights_.size(); ++i) consider(flights_[i].arr_end, 0, i, -1);
    for (size_t i = 0; i < notices_.size(); ++i) consider(notices_[i].time_s, 1, i, -1);
    for (int e = 0; e < 2; ++e) consider(earliestStart(e), 2, 0, e);
    if (type < 0) break;
    now_ = std::max(now_, best);
    if (type == 0) {
      completeArrival(idx);
    } else if (type == 1) {
      Notice n = std::move(notices_[idx]);
      notices_.erase(notices_.begin() + static_cast<long>(idx));
      End& en = ends_[n.end];
      if (n.ev.kind == PacketKind::kInstant && n.ev.ack) en.awaiting = false;
      if (n.ev.ack) {  // noack: neither delivered nor failed for the sender, never reported (below)
        if (n.ev.type == ModemEvent::kDelivered)
          ++en.counters.delivered;
        else
          ++en.counters.failed;
      }
      // Notifications go out in send order (what the AT interface promises).
      en.resolved.emplace(n.ev.id, std::move(n.ev));
      while (!en.order.empty()) {
        auto it = en.resolved.find(en.order.front());
        if (it == en.resolved.end()) break;
        it->second.time_s = std::max(it->second.time_s, now_);
        if (it->second.ack) en.out.push_back(std::move(it->second));
        en.resolved.erase(it);
        en.order.pop_front();
        if (en.unresolved > 0) --en.unresolved;
      }
    } else {
      startTransmission(who, best);
    }
  }
  now_ = t;
  for (End& en : ends_) {
    auto& h = en.tx_history;
    h.erase(std::remove_if(
                h.begin(), h.end(),
                [&](const std::pair<double, double>& iv) { return iv.second < now_ - 120.0; }),
            h.end());
  }
}

std::vector<ModemEvent> AcousticChannel::take(int end) {
  std::vector<ModemEvent> out;
  out.swap(ends_[check(end)].out);
  return out;
}

}  // namespace hrov_comms
