//! CMSDK APB UART (ARM DDI 0479): DATA at +0x00, STATE at +0x04 (bit 0 TX full, bit 1 RX
//! full), CTRL at +0x08 (bit 0 TX enable, bit 1 RX enable), BAUDDIV at +0x10.

use core::ptr::{read_volatile, write_volatile};

const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const BAUDDIV: usize = 0x10;
const TX_FULL: u32 = 1 << 0;
const RX_FULL: u32 = 1 << 1;

/// One CMSDK UART, polled.
#[derive(Debug)]
pub struct Uart {
    base: usize,
}

impl Uart {
    /// Enables the UART at `base` for transmit and receive at `baud` from `clock_hz`.
    ///
    /// # Safety
    /// `base` must be a CMSDK UART's register block, owned by this handle alone.
    pub unsafe fn new(base: usize, clock_hz: u32, baud: u32) -> Self {
        let u = Self { base };
        // SAFETY: the caller guarantees `base` is this UART's register block.
        unsafe {
            u.write(BAUDDIV, (clock_hz / baud).max(16));
            u.write(CTRL, 0b11);
        }
        u
    }

    unsafe fn read(&self, off: usize) -> u32 {
        // SAFETY: `base + off` is a register of the block the constructor was given.
        unsafe { read_volatile((self.base + off) as *const u32) }
    }

    unsafe fn write(&self, off: usize, v: u32) {
        // SAFETY: as for `read`.
        unsafe { write_volatile((self.base + off) as *mut u32, v) }
    }

    /// A received byte, if one is waiting.
    pub fn try_read(&mut self) -> Option<u8> {
        // SAFETY: registers of this UART.
        unsafe { (self.read(STATE) & RX_FULL != 0).then(|| self.read(DATA) as u8) }
    }

    /// Sends one byte, waiting while the transmit buffer is full.
    pub fn write_byte(&mut self, b: u8) {
        // SAFETY: registers of this UART.
        unsafe {
            while self.read(STATE) & TX_FULL != 0 {}
            self.write(DATA, u32::from(b));
        }
    }

    /// Sends every byte of `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_byte(b);
        }
    }
}
