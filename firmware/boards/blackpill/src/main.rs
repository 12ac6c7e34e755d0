//! The firmware image for an STM32F411CEU6 "Black Pill" (WeAct, 25 MHz crystal) driving a
//! TB6612FNG dual H-bridge, a kicker solenoid through a MOSFET, and a transparent serial radio
//! module (HC-12, APC220 or similar) at 115200 baud.
//!
//! Pin map (also in firmware/README.md):
//!
//! | function | pin | peripheral |
//! |---|---|---|
//! | radio RX (module TX) | PA10 | USART1 RX |
//! | radio TX (module RX) | PA9 | USART1 TX |
//! | left motor PWM (PWMA) | PA6 | TIM3 CH1, 20 kHz |
//! | right motor PWM (PWMB) | PA7 | TIM3 CH2, 20 kHz |
//! | left bridge AIN1 / AIN2 | PB0 / PB1 | GPIO |
//! | right bridge BIN1 / BIN2 | PB10 / PB12 | GPIO |
//! | bridge standby (STBY) | PB13 | GPIO, high once the outputs are braked |
//! | kicker gate | PB14 | GPIO, high while the solenoid fires |
//! | battery (divider tap) | PA1 | ADC1 IN1, 100 kΩ over 33 kΩ ([`Divider::BLACKPILL`]) |
//!
//! The robot id and team are build-time constants below; TIM5 (32-bit, 1 MHz) is the clock.
//!
//! Two guards beside the core's failsafe: the independent watchdog (IWDG), fed by every control
//! tick, resets the chip when the loop stops running ([`WATCHDOG_TIMEOUT`]); and the panic
//! handler brakes both motors, cuts the kicker and puts the bridge in standby by writing the
//! registers itself, before it halts (and the unfed IWDG then resets the chip).
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use embedded_hal_nb::serial::{Read, Write};
use firmware::{
    Instant, Monotonic, RobotConfig, RobotCore, Ticker,
    battery::{BatteryAdc, BatteryMonitor, Divider},
    hw::{Motor, Robot},
    time::CONTROL_PERIOD,
};
use stm32f4xx_hal::{
    adc::{
        Adc,
        config::{AdcConfig, Clock, SampleTime},
    },
    gpio::{Analog, Output, PA1, PB0, PB1, PB10, PB12, PB14},
    pac,
    prelude::*,
    rcc::Config,
    timer::{CounterUs, PwmChannel},
    watchdog::IndependentWatchdog,
};

type LeftMotor = Motor<PwmChannel<pac::TIM3, 0>, PB0<Output>, PB1<Output>>;
type RightMotor = Motor<PwmChannel<pac::TIM3, 1>, PB10<Output>, PB12<Output>>;

/// This robot's id (set per robot before flashing).
const ROBOT_ID: u8 = 0;
/// This team's link id.
const TEAM: u8 = 0;
/// The battery's divider tap on PA1, read by ADC1 against its reference as calibrated at start
/// (the chip's internal reference voltage and its factory calibration: a VDDA off 3.3 V does
/// not skew the reading). The longest sampling time, 480 ADC cycles (20 µs at the 24 MHz ADC
/// clock), lets the 100 nF across the divider's 25 kΩ source charge the sampling capacitor.
struct BatteryTap {
    adc: Adc<pac::ADC1>,
    pin: PA1<Analog>,
}

impl BatteryAdc for BatteryTap {
    type Error = core::convert::Infallible;

    fn read_tap_mv(&mut self) -> Result<u16, Self::Error> {
        let raw = self.adc.convert(&self.pin, SampleTime::Cycles_480);
        Ok(self.adc.sample_to_millivolts(raw))
    }
}

/// Time without a control tick after which the independent watchdog resets the chip: 48 ms,
/// far above the 1 ms control period (and the ~2 ms a telemetry reply takes to send), far
/// below the core's 100 ms failsafe. The HAL counts the IWDG in steps of 8 ms of its nominal
/// 32 kHz LSI clock, so a multiple of 8 ms is programmed exactly; the LSI's spread on the
/// STM32F411 (17–47 kHz) makes the real timeout 33–90 ms. During the reset every pin is a
/// floating input and the TB6612FNG's internal 200 kΩ pull-downs hold STBY (and every input)
/// low: standby, outputs off. The firmware then comes up braked until the first valid frame.
const WATCHDOG_TIMEOUT: fugit::MillisDurationU32 = fugit::MillisDurationU32::from_ticks(48);

/// TIM5 counting microseconds over its full 32 bits.
struct Tim5Clock(CounterUs<pac::TIM5>);

impl Monotonic for Tim5Clock {
    fn now(&self) -> Instant {
        Instant::from_micros(self.0.now().ticks())
    }
}

#[entry]
fn main() -> ! {
    let Some(dp) = pac::Peripherals::take() else { halt() };
    let mut rcc = dp.RCC.freeze(Config::hse(25.MHz()).sysclk(96.MHz()));
    let gpioa = dp.GPIOA.split(&mut rcc);
    let gpiob = dp.GPIOB.split(&mut rcc);

    let mut counter = dp.TIM5.counter_us(&mut rcc);
    // The longest period TIM5 takes: it wraps after 2^32 - 1 µs (71.6 min).
    if counter.start(fugit::TimerDurationU32::from_ticks(u32::MAX)).is_err() {
        halt()
    }
    let clock = Tim5Clock(counter);

    let Ok(serial) = dp.USART1.serial((gpioa.pa9, gpioa.pa10), 115_200.bps(), &mut rcc) else { halt() };
    let (mut tx, mut rx) = serial.split();

    let (_, (ch1, ch2, ..)) = dp.TIM3.pwm_hz(20.kHz(), &mut rcc);
    let mut pwm_left = ch1.with(gpioa.pa6);
    let mut pwm_right = ch2.with(gpioa.pa7);
    pwm_left.enable();
    pwm_right.enable();
    let left = Motor::new(pwm_left, gpiob.pb0.into_push_pull_output(), gpiob.pb1.into_push_pull_output());
    let right = Motor::new(pwm_right, gpiob.pb10.into_push_pull_output(), gpiob.pb12.into_push_pull_output());
    let kicker = gpiob.pb14.into_push_pull_output();
    let mut standby = gpiob.pb13.into_push_pull_output();
    // PCLK2 is 96 MHz: a quarter is 24 MHz, within the ADC's 36 MHz.
    let adc = Adc::new(dp.ADC1, true, AdcConfig::default().clock(Clock::Pclk2_div_4), &mut rcc);
    let mut battery_tap = BatteryTap { adc, pin: gpioa.pa1.into_analog() };
    let mut battery = BatteryMonitor::new(Divider::BLACKPILL);

    // In a static, so that the image's static RAM counts the whole robot state.
    let Some(robot) = cortex_m::singleton!(: Robot<LeftMotor, RightMotor, PB14<Output>> =
        Robot::new(RobotCore::new(RobotConfig::new(ROBOT_ID, TEAM)), left, right, kicker))
    else {
        halt()
    };
    // Brake both motors and lower the kicker before the bridge leaves standby. GPIO and PWM
    // writes on this chip cannot fail (a failure would be counted by `poll` in telemetry).
    let _ = robot.poll(&clock);

    // From here on a stalled loop resets the chip. A debugger's halt stops the watchdog too,
    // so that stepping through the code does not reset it.
    let mut watchdog = IndependentWatchdog::new(dp.IWDG);
    watchdog.stop_on_debug(&dp.DBGMCU, true);
    watchdog.start(WATCHDOG_TIMEOUT);
    standby.set_high();

    let mut wire = [0; proto::uplink::MAX_WIRE_LEN];
    let mut control = Ticker::new(CONTROL_PERIOD);
    loop {
        // Drain the receive register; a framing or overrun error drops the byte, and the
        // frame it belonged to then fails its CRC.
        loop {
            match rx.read() {
                Ok(b) => robot.on_byte(b, &clock),
                Err(nb::Error::WouldBlock) => break,
                Err(nb::Error::Other(_)) => {}
            }
        }
        let now = clock.now();
        if control.due(now) {
            // A failed write is counted by `poll` and goes out in telemetry (`hw_errors`); what
            // did not reach the hardware is written again at the next tick.
            let _ = robot.poll(&clock);
            // Every tenth tick, one 20 µs conversion.
            let Ok(()) = battery.poll(&mut battery_tap, now);
            watchdog.feed();
        }
        if let Some(t) = robot.core.take_telemetry(battery.millivolts(), now) {
            for &b in t.to_wire(&mut wire) {
                let _ = nb::block!(tx.write(b));
            }
        }
    }
}

fn halt() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}

/// Brakes both motors, lowers the kicker and puts the bridge in standby, then halts; the IWDG,
/// no longer fed, resets the chip after [`WATCHDOG_TIMEOUT`] (if it was started), and the
/// firmware comes up braked.
///
/// The pins and the PWM timer belong to the robot, which the panic may have left anywhere, so
/// the handler writes the registers itself. Writes to a peripheral not set up yet (a panic
/// during start-up) change nothing: its clock is off, or its pins are still inputs.
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    cortex_m::interrupt::disable();
    // SAFETY: stealing GPIOB and TIM3 is sound here: interrupts are off and the main loop never
    // runs again, so nothing else touches them. Only write-only or plain-store registers are
    // written (BSRR sets and clears pins atomically; CCR holds a duty), no read-modify-write.
    let (gpiob, tim3) = unsafe { (pac::GPIOB::steal(), pac::TIM3::steal()) };
    // Both duties to zero (PWMA, PWMB low)...
    tim3.ccr1().write(|w| w.ccr().set(0));
    tim3.ccr2().write(|w| w.ccr().set(0));
    // ...the kicker gate low, both motors to short brake (AIN1, AIN2, BIN1, BIN2 high)...
    gpiob.bsrr().write(|w| w.br14().reset().bs0().set_().bs1().set_().bs10().set_().bs12().set_());
    // ...then the bridge to standby (STBY low): its outputs off.
    gpiob.bsrr().write(|w| w.br13().reset());
    halt()
}
