// USART1 of the STM32F405 (on the Crazyflie 2.x and netduinoplus2 boards; QEMU's stm32f2xx-usart):
// 8N1, received bytes taken by the RXNE interrupt into a ring, transmission polled on TXE. The
// ByteStream of eta/port/serial_link.hpp: SerialLink runs the radio port on top of it.
#pragma once
#include <cstddef>
#include <cstdint>

#include "eta/port/serial_link.hpp"

namespace eta::port::stm32f405 {

inline constexpr std::size_t kUsartRxRing = 1024;  ///< received bytes the interrupt can hold [bytes]

/// Clocks, 115200 baud at APB2 = 84 MHz, transmitter, receiver, the RXNE interrupt in the NVIC.
void usart1_init() noexcept;
/// The UART as the serial link's byte stream (write: as many bytes as TXE takes now).
ByteStream usart1_stream() noexcept;
/// True when no received byte waits (call with interrupts masked before WFI).
bool usart1_rx_empty() noexcept;
/// Bytes lost because the ring was full (the line delivered faster than the firmware read).
std::uint32_t usart1_rx_overruns() noexcept;
/// Sends bytes synchronously (fault handlers: no interrupts, no ring).
void usart1_write_blocking(const std::uint8_t* bytes, std::size_t len) noexcept;

}  // namespace eta::port::stm32f405
