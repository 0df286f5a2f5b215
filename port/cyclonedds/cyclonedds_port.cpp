#include "eta/port/cyclonedds.hpp"

#include <type_traits>

#include "../posix/posix_clock.hpp"
#include "dds/dds.h"
#include "eta_frame.h"

namespace eta::port {
namespace {

static_assert(std::is_same<dds_entity_t, std::int32_t>::value, "DdsPort stores dds_entity_t as int32");
constexpr std::uint32_t kMaxPayload = 255;  ///< the IDL bound: the largest frame any eta MTU allows
constexpr std::int32_t kHistoryDepth = 32;

std::uint64_t dds_port_now(void*) noexcept { return posix::monotonic_us(); }

Status fail(DdsPort& p, dds_return_t rc) noexcept {
  p.stats.last_error = rc;
  cyclonedds_close(p);
  return Status::Unavailable;
}

Status dds_port_init(void* ctx) noexcept {
  auto& p = *static_cast<DdsPort*>(ctx);
  cyclonedds_close(p);
  p.stats = DdsStats{};
  if (p.self_id == kBroadcastId) return Status::InvalidArgument;
  const dds_entity_t pp = dds_create_participant(p.domain_id, nullptr, nullptr);
  if (pp < 0) return fail(p, pp);
  p.participant = pp;
  dds_qos_t* qos = dds_create_qos();
  if (p.reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kHistoryDepth);
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  const dds_entity_t topic = dds_create_topic(pp, &eta_dds_Frame_desc, "eta_frames", qos, nullptr);
  const dds_entity_t reader = topic < 0 ? topic : dds_create_reader(pp, topic, qos, nullptr);
  const dds_entity_t writer = reader < 0 ? reader : dds_create_writer(pp, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) return fail(p, writer);
  p.topic = topic;
  p.reader = reader;
  p.writer = writer;
  return Status::Ok;
}

std::int32_t dds_port_send(void* ctx, std::uint16_t dest, const std::uint8_t* frame, std::size_t len) noexcept {
  auto& p = *static_cast<DdsPort*>(ctx);
  if (p.writer <= 0) return error_code(Status::Unavailable);
  if (len > kMaxPayload) return error_code(Status::NoBufs);
  eta_dds_Frame s{};
  s.sender = p.self_id;
  s.dest = dest;
  s.payload._maximum = static_cast<std::uint32_t>(len);
  s.payload._length = static_cast<std::uint32_t>(len);
  s.payload._buffer = const_cast<std::uint8_t*>(frame);  // DEV-003: only read by dds_write
  s.payload._release = false;
  const dds_return_t rc = dds_write(p.writer, &s);
  if (rc < 0) {
    ++p.stats.tx_errors;
    p.stats.last_error = rc;
    return error_code(Status::Full);
  }
  ++p.stats.tx_samples;
  return static_cast<std::int32_t>(len);
}

std::int32_t dds_port_recv(void* ctx, std::uint8_t* buf, std::size_t cap, RxMeta* meta) noexcept {
  auto& p = *static_cast<DdsPort*>(ctx);
  if (p.reader <= 0) return error_code(Status::Unavailable);
  for (;;) {
    void* samples[1] = {nullptr};  // null: DDS lends its own sample memory
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(p.reader, samples, info, 1, 1);
    if (n == 0) return 0;
    if (n < 0) {
      p.stats.last_error = n;
      return error_code(Status::Unavailable);
    }
    const auto* s = static_cast<const eta_dds_Frame*>(samples[0]);
    std::int32_t result = 0;
    bool deliver = info[0].valid_data && s->sender != p.self_id;
    if (deliver && s->dest != kBroadcastId && s->dest != p.self_id) {
      ++p.stats.rx_other_dest;
      deliver = false;
    }
    if (deliver && s->payload._length > cap) {
      ++p.stats.rx_oversize;
      result = error_code(Status::NoBufs);
    } else if (deliver) {
      for (std::uint32_t k = 0; k < s->payload._length; ++k) buf[k] = s->payload._buffer[k];
      result = static_cast<std::int32_t>(s->payload._length);
      ++p.stats.rx_frames;
      // DDS has no reception time: the writer's source timestamp (CLOCK_REALTIME) on this clock.
      if (meta != nullptr) *meta = RxMeta{s->sender, 0, posix::realtime_to_monotonic_us(info[0].source_timestamp)};
    }
    (void)dds_return_loan(p.reader, samples, n);
    if (result != 0) return result;
  }
}

RadioCaps dds_port_caps(void*) noexcept { return RadioCaps{0, 1}; }

constexpr RadioOps kDdsOps{&dds_port_init, &dds_port_send, &dds_port_recv, &dds_port_now, &dds_port_caps};

}  // namespace

const RadioOps& cyclonedds_ops() noexcept { return kDdsOps; }

std::int32_t cyclonedds_matched(const DdsPort& p) noexcept {
  if (p.reader <= 0 || p.writer <= 0) return error_code(Status::Unavailable);
  dds_subscription_matched_status_t sub{};
  dds_publication_matched_status_t pub{};
  if (dds_get_subscription_matched_status(p.reader, &sub) < 0 || dds_get_publication_matched_status(p.writer, &pub) < 0) {
    return error_code(Status::Unavailable);
  }
  const std::uint32_t m = sub.current_count < pub.current_count ? sub.current_count : pub.current_count;
  return static_cast<std::int32_t>(m);
}

void cyclonedds_close(DdsPort& p) noexcept {
  if (p.participant > 0) (void)dds_delete(p.participant);
  p.participant = p.topic = p.reader = p.writer = 0;
}

}  // namespace eta::port
