#include "eta/sim/medium.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "eta/wire/codec.hpp"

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

enum Purpose : std::uint64_t { kBernoulli = 1, kBurst, kDistance, kDelay, kDup, kCorrupt, kCorruptBit, kAttack };

void put_u16(std::vector<std::uint8_t>& f, std::size_t at, std::uint16_t v) {
  f[at] = static_cast<std::uint8_t>(v & 0xFF);
  f[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
/// The CRC over all but the last two bytes, written into them.
void seal(std::vector<std::uint8_t>& f) { put_u16(f, f.size() - wire::kCrcBytes, wire::crc16(f.data(), f.size() - wire::kCrcBytes)); }

}  // namespace

double uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  const std::uint64_t h = mix(mix(mix(mix(seed ^ mix(a)) ^ b) ^ c) ^ d);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

LinkFate link_fate(const LossModel& m, std::uint64_t seed, std::uint16_t s, std::uint16_t r, std::uint64_t n,
                   std::size_t len, bool lost_before, double distance2, bool& burst_bad) {
  auto u = [&](std::uint64_t purpose) { return uniform(seed, s, r, n, purpose); };
  LinkFate f;
  f.lost = lost_before;
  if (!f.lost && m.bernoulli > 0 && u(kBernoulli) < m.bernoulli) f.lost = true;
  if (!f.lost && m.distance > 0 && u(kDistance) < m.distance * distance2) f.lost = true;
  if (m.burst) {
    // The link's state moves along its own frames (in the sender's order): deterministic.
    const double t = u(kBurst);
    burst_bad = burst_bad ? !(t < m.burst_bg) : t < m.burst_gb;
    if (!f.lost && burst_bad && u(kBernoulli + 100) < m.burst_loss) f.lost = true;
  }
  if (f.lost) return f;
  if (m.corrupt > 0 && u(kCorrupt) < m.corrupt && len > 0) {
    f.corrupt_bit = static_cast<long>(u(kCorruptBit) * static_cast<double>(len * 8));
  }
  f.delayed = m.delay > 0 && u(kDelay) < m.delay;
  f.twice = m.dup > 0 && u(kDup) < m.dup;
  return f;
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

std::string parse_attack(const std::string& spec, Attack& a) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return "bad attack '" + spec + "' (expected forge:P, replay:P or spoof:ID)";
  const std::string name = spec.substr(0, colon), value = spec.substr(colon + 1);
  if (name == "forge" || name == "replay") {
    if (!parse_prob(value, a.p)) return "bad probability in '" + spec + "' (expected a number in [0, 1])";
    a.kind = name == "forge" ? Attack::Forge : Attack::Replay;
    return "";
  }
  if (name == "spoof") {
    char* end = nullptr;
    const long id = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || id < 0 || id > 65534) return "spoof: expected a robot id in [0, 65534]";
    a.kind = Attack::Spoof;
    a.spoof_id = static_cast<std::uint16_t>(id);
    return "";
  }
  return "unknown attack '" + name + "' (forge, replay, spoof)";
}

Medium::Medium(std::size_t robots, std::uint64_t seed, const LossModel& loss, const model::Rect<double>& box,
               const Attack& attack)
    : seed_(seed), loss_(loss), box_(box), slots_(robots), ids_(robots), pos_(robots), comm_(robots), counter_(robots),
      muted_(robots, false), inbox_(robots), inbox_head_(robots), attack_(attack), inject_end_(robots, 0) {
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
    const bool partitioned = loss_.partition_from >= 0 && step_ >= loss_.partition_from && step_ <= loss_.partition_to &&
                             ((pos_[from].x < mid) != (pos_[to].x < mid));
    bool no_burst = false;
    const LinkFate fate = link_fate(loss_, seed_, s, r, n, len, partitioned, range > 0 ? d2 / (range * range) : 0,
                                    loss_.burst ? burst_bad_[{s, r}] : no_burst);
    if (fate.lost) {
      ++st.lost;
      continue;
    }
    Pending p{phase_ + 1, s, n, to, std::vector<std::uint8_t>(frame, frame + len)};
    if (fate.corrupt_bit >= 0) {
      const auto bit = static_cast<std::size_t>(fate.corrupt_bit);
      p.bytes[bit / 8] = static_cast<std::uint8_t>(p.bytes[bit / 8] ^ (1u << (bit % 8)));
      ++st.corrupted;
    }
    if (fate.delayed) {
      p.due += 1;
      ++st.delayed;
    }
    const bool twice = fate.twice;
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
  if (attack_.kind == Attack::Replay) {  // what the attacker captures: every frame delivered (bounded)
    for (const auto& p : due) {
      if (captured_.size() == 512) captured_.erase(captured_.begin());
      captured_.emplace_back(step_, p.bytes);
    }
  }
  if (attack_.kind != Attack::None) inject(due);
  for (auto& p : due) {
    hash_.mix(p.sender);
    hash_.mix(ids_[p.to]);
    for (std::uint8_t b : p.bytes) hash_.byte(b);
    inbox_[p.to].push_back(std::move(p));
  }
}

std::vector<std::uint8_t> Medium::forged(std::size_t to) const {
  auto u = [&](std::uint64_t what) { return uniform(seed_, kAttack, phase_, to * 16, what); };
  auto pick = [&](std::uint64_t what, std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(u(what) * static_cast<double>(n)));
  };
  const bool tagged = attack_.authenticated;
  const std::size_t head = wire::kHeaderBytes, tail = wire::kCrcBytes + (tagged ? wire::kTagBytes : 0);
  const std::size_t len = head + tail + pick(1, kMtu - head - tail + 1);
  std::vector<std::uint8_t> f(len);
  for (std::size_t b = 0; b < len; ++b) f[b] = static_cast<std::uint8_t>(pick(100 + b, 256));
  f[0] = tagged ? wire::kVersionAuth : wire::kVersion;
  f[1] = static_cast<std::uint8_t>(1 + pick(2, wire::kMsgTypeCount - 1));
  std::size_t from = pick(3, ids_.size());
  if (from == to) from = (from + 1) % ids_.size();
  put_u16(f, 2, ids_[from]);
  put_u16(f, 6, static_cast<std::uint16_t>(step_));
  seal(f);
  return f;
}

void Medium::inject(std::vector<Pending>& due) {
  std::vector<Pending> front;
  const std::uint16_t round = static_cast<std::uint16_t>(step_);
  for (std::size_t to = 0; to < ids_.size(); ++to) {
    std::vector<std::vector<std::uint8_t>> frames;
    if (attack_.kind == Attack::Forge && uniform(seed_, kAttack, phase_, to, 1) < attack_.p) {
      frames.push_back(forged(to));
    } else if (attack_.kind == Attack::Replay && uniform(seed_, kAttack, phase_, to, 2) < attack_.p) {
      std::vector<std::size_t> old;  // frames of an earlier period
      for (std::size_t c = 0; c < captured_.size(); ++c) {
        if (captured_[c].first < step_) old.push_back(c);
      }
      if (!old.empty()) {
        const auto c = old[std::min(old.size() - 1, static_cast<std::size_t>(uniform(seed_, kAttack, phase_, to, 3) *
                                                                              static_cast<double>(old.size())))];
        std::vector<std::uint8_t> f = captured_[c].second;
        if (f.size() >= wire::kHeaderBytes + wire::kCrcBytes) {
          put_u16(f, 6, round);
          seal(f);
          frames.push_back(f);
        }
      }
    } else if (attack_.kind == Attack::Spoof && ids_[to] != attack_.spoof_id) {
      // Well-formed frames as spoof_id; to an authenticated team, tagged under the outsider's own
      // key (it has not the team's).
      const wire::AuthKey outsider{};
      std::uint8_t buf[wire::kMaxFrameBytes];
      const wire::Pt corner{static_cast<float>(box_.lo.x) + 0.5f, static_cast<float>(box_.lo.y) + 0.5f};
      auto frame = [&](wire::MsgType t, auto&& fill) {
        wire::FrameWriter w(buf, kMtu, attack_.authenticated ? &outsider : nullptr);
        w.begin(wire::Header{wire::kVersion, t, attack_.spoof_id, spoof_seq_++, round});
        fill(w);
        frames.emplace_back(buf, buf + w.finish());
      };
      frame(wire::MsgType::State, [&](wire::FrameWriter& w) { (void)w.put_state(wire::StateMsg{corner, 1, 1, 50}); });
      frame(wire::MsgType::Directive, [&](wire::FrameWriter& w) {
        (void)w.begin_directives(wire::ScoreTag{255, 255, 255, 255});
        (void)w.put_directive(wire::DirectiveEntry{ids_[to], corner});
      });
      frame(wire::MsgType::Assignment, [&](wire::FrameWriter& w) {
        (void)w.begin_list();
        for (std::uint8_t id = 0; id < 12; ++id) (void)w.put_assignment(id);
      });
    }
    for (auto& f : frames) {
      const auto sender = static_cast<std::uint16_t>(f.size() >= 4 ? (f[2] | (f[3] << 8)) : 0);
      front.push_back(Pending{phase_, sender, 0, to, std::move(f)});
      ++injected_total_;
    }
  }
  // Attacker frames first among each receiver's new frames (all is sorted by receiver again). A
  // receiver that read everything before gets a "no more" after them (inject_end_, an index into
  // its inbox), so the caller can count what it accepted of them.
  std::vector<Pending> all;
  all.reserve(front.size() + due.size());
  std::size_t a = 0, b = 0;
  for (std::size_t to = 0; to < ids_.size(); ++to) {
    std::size_t n = 0;
    while (a < front.size() && front[a].to == to) {
      all.push_back(std::move(front[a++]));
      ++n;
    }
    while (b < due.size() && due[b].to == to) all.push_back(std::move(due[b++]));
    const bool read_all = inbox_head_[to] >= inbox_[to].size();
    inject_end_[to] = read_all && n > 0 ? inbox_[to].size() + n : 0;
  }
  due = std::move(all);
}

std::int32_t Medium::recv(std::size_t at, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) {
  auto& box = inbox_[at];
  std::size_t& head = inbox_head_[at];
  if (inject_end_[at] > 0 && head == inject_end_[at]) {
    inject_end_[at] = 0;  // the attacker's frames are read: "no more" once
    return 0;
  }
  if (head >= box.size()) {
    box.clear();
    head = 0;
    inject_end_[at] = 0;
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
