#include "usart.hpp"

namespace eta::port::stm32f405 {
namespace {

constexpr std::uintptr_t kRccApb2Enr = 0x40023844u;
constexpr std::uintptr_t kUsart1 = 0x40011000u;
constexpr std::uintptr_t kSr = kUsart1 + 0x00, kDr = kUsart1 + 0x04, kBrr = kUsart1 + 0x08, kCr1 = kUsart1 + 0x0C;
constexpr std::uint32_t kSrRxne = 1u << 5, kSrTxe = 1u << 7, kSrOre = 1u << 3;
constexpr std::uint32_t kCr1Ue = 1u << 13, kCr1Rxneie = 1u << 5, kCr1Te = 1u << 3, kCr1Re = 1u << 2;
constexpr std::uintptr_t kNvicIser1 = 0xE000E104u;
constexpr unsigned kUsart1Irq = 37;

volatile std::uint32_t& reg(std::uintptr_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }

// Single producer (the interrupt), single consumer (the main loop): indices only ever grow.
std::uint8_t g_ring[kUsartRxRing];
volatile std::uint32_t g_head = 0, g_tail = 0, g_overruns = 0;

std::size_t write(void*, const std::uint8_t* bytes, std::size_t len) {
  std::size_t n = 0;
  while (n < len && (reg(kSr) & kSrTxe) != 0) reg(kDr) = bytes[n++];
  return n;
}

std::size_t read(void*, std::uint8_t* buf, std::size_t cap) {
  std::size_t n = 0;
  std::uint32_t tail = g_tail;
  while (n < cap && tail != g_head) buf[n++] = g_ring[tail++ % kUsartRxRing];
  g_tail = tail;
  return n;
}

}  // namespace

void usart1_init() noexcept {
  reg(kRccApb2Enr) |= 1u << 4;   // USART1EN
  reg(kBrr) = 0x2D9;             // 84 MHz / 115200
  reg(kCr1) = kCr1Ue | kCr1Te | kCr1Re | kCr1Rxneie;
  reg(kNvicIser1) = 1u << (kUsart1Irq - 32);
}

ByteStream usart1_stream() noexcept { return ByteStream{&write, &read, nullptr}; }
bool usart1_rx_empty() noexcept { return g_head == g_tail; }
std::uint32_t usart1_rx_overruns() noexcept { return g_overruns; }

void usart1_write_blocking(const std::uint8_t* bytes, std::size_t len) noexcept {
  for (std::size_t n = 0; n < len; ++n) {
    while ((reg(kSr) & kSrTxe) == 0) {
    }
    reg(kDr) = bytes[n];
  }
}

}  // namespace eta::port::stm32f405

extern "C" void USART1_IRQHandler() {
  using namespace eta::port::stm32f405;
  for (;;) {
    const std::uint32_t sr = reg(kSr);
    if ((sr & (kSrRxne | kSrOre)) == 0) return;
    const auto b = static_cast<std::uint8_t>(reg(kDr));  // reading DR after SR clears RXNE and ORE
    if ((sr & kSrOre) != 0) g_overruns = g_overruns + 1;
    if (g_head - g_tail == kUsartRxRing) {
      g_overruns = g_overruns + 1;
      continue;
    }
    g_ring[g_head % kUsartRxRing] = b;
    g_head = g_head + 1;
  }
}
