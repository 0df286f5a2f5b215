#include "eta/sim/medium.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace eta::sim {
namespace {

std::uint64_t mix(std::uint64_t z) {  // SplitMix64 finaliser
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

bool parse_prob(const std::string& s, double& p) {
  char* end = nullptr;
  p = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && p >= 0 && p <= 1;
}

enum Purpose : std::uint64_t { kBernoulli = 1, kBurst, kDistance, kDelay, kDup, kCorrupt, kCorruptBit };

}  // namespace

double uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  const std::uint64_t h = mix(mix(mix(mix(seed ^ mix(a)) ^ b) ^ c) ^ d);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

std::string parse_loss(const std::string& spec, LossModel& m) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return "bad loss model '" + spec + "' (expected NAME:VALUE)";
  const std::string name = spec.substr(0, colon), value = spec.substr(colon + 1);
  double p = 0;
  if (name == "bernoulli" || name == "distance" || name == "delay" || name == "dup" || name == "corrupt") {
    if (!parse_prob(value, p)) return "bad probability in '" + spec + "' (expected a number in [0, 1])";
    (name == "bernoulli" ? m.bernoulli : name == "distance" ? m.distance : name == "delay" ? m.delay
                                                          : name == "dup"    ? m.dup
                                                                             : m.corrupt) = p;
    return "";
  }
  if (name == "burst") {
    std::vector<double> v;
    std::size_t start = 0;
    while (start <= value.size()) {
      const auto comma = value.find(',', start);
      const std::string tok = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!parse_prob(tok, p)) return "bad probability in '" + spec + "'";
      v.push_back(p);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (v.size() < 2 || v.size() > 3) return "burst: expected PGB,PBG[,LOSS_BAD]";
    m.burst = true;
    m.burst_gb = v[0];
    m.burst_bg = v[1];
    m.burst_loss = v.size() == 3 ? v[2] : 1.0;
    return "";
  }
  if (name == "partition") {
    const auto dash = value.find('-');
    if (dash == std::string::npos) return "partition: expected A-B (steps)";
    const std::string first = value.substr(0, dash), second = value.substr(dash + 1);
    char* end = nullptr;
    const long a = std::strtol(first.c_str(), &end, 10);
    if (first.empty() || *end != '\0') return "partition: expected A-B (steps)";
    const long b = std::strtol(second.c_str(), &end, 10);
    if (second.empty() || *end != '\0' || a < 0 || b < a) return "partition: expected A-B with 0 <= A <= B";
    m.partition_from = static_cast<int>(a);
    m.partition_to = static_cast<int>(b);
    return "";
  }
  return "unknown loss model '" + name + "' (bernoulli, burst, distance, partition, delay, dup, corrupt)";
}

Medium::Medium(std::size_t robots, std::uint64_t seed, const LossModel& loss, const model::Rect<double>& box)
    : seed_(seed), loss_(loss), box_(box), slots_(robots), ids_(robots), pos_(robots), comm_(robots), counter_(robots),
      muted_(robots, false), inbox_(robots), inbox_head_(robots) {
  for (std::size_t i = 0; i < robots; ++i) slots_[i] = Slot{this, i};
}

void Medium::place(std::size_t i, std::uint16_t id, model::Point<double> pos, double comm) {
  ids_[i] = id;
  pos_[i] = pos;
  comm_[i] = comm;
}

const port::RadioOps& Medium::ops() {
  static const port::RadioOps table{
      nullptr,
      [](void* ctx, std::uint16_t dest, const std::uint8_t* f, std::size_t len) {
        auto* s = static_cast<Slot*>(ctx);
        return s->m->send(s->index, dest, f, len);
      },
      [](void* ctx, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) {
        auto* s = static_cast<Slot*>(ctx);
        return s->m->recv(s->index, buf, cap, meta);
      },
      [](void* ctx) { return static_cast<std::uint64_t>(static_cast<Slot*>(ctx)->m->phase_); },
      [](void*) { return port::RadioCaps{0, 1}; }};
  return table;
}

std::int32_t Medium::send(std::size_t from, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) {
  if (len > 255) return port::error_code(Status::NoBufs);
  const std::uint64_t n = counter_[from]++;
  ++frames_sent_;
  bytes_sent_ += len;
  max_frame_ = std::max(max_frame_, len);
  const std::uint16_t s = ids_[from];
  if (muted_[from]) return static_cast<std::int32_t>(len);  // accepted by the radio, heard by nobody
  const double mid = 0.5 * (box_.lo.x + box_.hi.x);
  for (std::size_t to = 0; to < ids_.size(); ++to) {
    if (to == from || (dest != port::kBroadcastId && dest != ids_[to])) continue;
    const double dx = pos_[to].x - pos_[from].x, dy = pos_[to].y - pos_[from].y;
    const double range = std::min(comm_[to], comm_[from]);
    const double d2 = dx * dx + dy * dy;
    if (d2 > range * range) continue;
    const std::uint16_t r = ids_[to];
    LinkStats& st = links_[{s, r}];
    ++st.sent;
    auto u = [&](std::uint64_t purpose) { return uniform(seed_, s, r, n, purpose); };
    bool lost = false;
    if (loss_.partition_from >= 0 && step_ >= loss_.partition_from && step_ <= loss_.partition_to &&
        ((pos_[from].x < mid) != (pos_[to].x < mid))) {
      lost = true;
    }
    if (!lost && loss_.bernoulli > 0 && u(kBernoulli) < loss_.bernoulli) lost = true;
    if (!lost && loss_.distance > 0 && range > 0 && u(kDistance) < loss_.distance * d2 / (range * range)) lost = true;
    if (loss_.burst) {
      // The link's state moves along its own frames (in the sender's order): deterministic.
      bool& bad = burst_bad_[{s, r}];
      const double t = u(kBurst);
      bad = bad ? !(t < loss_.burst_bg) : t < loss_.burst_gb;
      if (!lost && bad && u(kBernoulli + 100) < loss_.burst_loss) lost = true;
    }
    if (lost) {
      ++st.lost;
      continue;
    }
    Pending p{phase_ + 1, s, n, to, std::vector<std::uint8_t>(frame, frame + len)};
    if (loss_.corrupt > 0 && u(kCorrupt) < loss_.corrupt && len > 0) {
      const auto bit = static_cast<std::size_t>(u(kCorruptBit) * static_cast<double>(len * 8));
      p.bytes[bit / 8] = static_cast<std::uint8_t>(p.bytes[bit / 8] ^ (1u << (bit % 8)));
      ++st.corrupted;
    }
    if (loss_.delay > 0 && u(kDelay) < loss_.delay) {
      p.due += 1;
      ++st.delayed;
    }
    const bool twice = loss_.dup > 0 && u(kDup) < loss_.dup;
    st.bytes += len;
    ++st.delivered;
    pending_.push_back(p);
    if (twice) {
      ++st.duplicated;
      ++st.delivered;
      pending_.push_back(p);
    }
  }
  return static_cast<std::int32_t>(len);
}

void Medium::advance() {
  ++phase_;
  std::vector<Pending> due, later;
  for (auto& p : pending_) (p.due <= phase_ ? due : later).push_back(std::move(p));
  pending_ = std::move(later);
  std::stable_sort(due.begin(), due.end(), [](const Pending& a, const Pending& b) {
    return a.to != b.to ? a.to < b.to : a.sender != b.sender ? a.sender < b.sender : a.counter < b.counter;
  });
  for (auto& p : due) {
    hash_ ^= p.sender;
    hash_ *= 1099511628211ull;
    hash_ ^= ids_[p.to];
    hash_ *= 1099511628211ull;
    for (std::uint8_t b : p.bytes) {
      hash_ ^= b;
      hash_ *= 1099511628211ull;
    }
    inbox_[p.to].push_back(std::move(p));
  }
}

std::int32_t Medium::recv(std::size_t at, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) {
  auto& box = inbox_[at];
  std::size_t& head = inbox_head_[at];
  if (head >= box.size()) {
    box.clear();
    head = 0;
    return 0;
  }
  const Pending& p = box[head++];
  if (p.bytes.size() > cap) return port::error_code(Status::NoBufs);
  std::copy(p.bytes.begin(), p.bytes.end(), buf);
  if (tap) tap(at, p.bytes.data(), p.bytes.size());
  if (meta != nullptr) *meta = port::RxMeta{p.sender, 0, phase_};
  return static_cast<std::int32_t>(p.bytes.size());
}

LinkStats Medium::total() const {
  LinkStats t;
  for (const auto& [k, v] : links_) {
    t.sent += v.sent;
    t.delivered += v.delivered;
    t.lost += v.lost;
    t.duplicated += v.duplicated;
    t.corrupted += v.corrupted;
    t.delayed += v.delayed;
    t.bytes += v.bytes;
  }
  return t;
}

}  // namespace eta::sim
