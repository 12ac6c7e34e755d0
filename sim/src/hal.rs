//! The simulated HAL under each robot's firmware: a PWM channel and output pins that hold the
//! level the firmware wrote, implementing the same embedded-hal 1.0 traits as the MCU's
//! peripherals, so the firmware's hardware seam (`firmware::hw`) runs unchanged in the sim.

use core::convert::Infallible;

use embedded_hal::{digital, pwm};
use firmware::{
    RobotCore,
    drive::DUTY_SCALE,
    hw::{Motor, Robot},
};

/// A PWM channel: the last duty written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SimPwm {
    duty: u16,
}

impl SimPwm {
    /// The duty as a fraction of full scale, 0..=1.
    pub fn fraction(&self) -> f32 {
        f32::from(self.duty) / f32::from(DUTY_SCALE)
    }
}

impl pwm::ErrorType for SimPwm {
    type Error = Infallible;
}

impl pwm::SetDutyCycle for SimPwm {
    fn max_duty_cycle(&self) -> u16 {
        DUTY_SCALE
    }
    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Infallible> {
        self.duty = duty.min(DUTY_SCALE);
        Ok(())
    }
}

/// An output pin: the last level written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SimPin {
    high: bool,
}

impl SimPin {
    /// Whether the pin is high.
    pub fn is_high(&self) -> bool {
        self.high
    }
}

impl digital::ErrorType for SimPin {
    type Error = Infallible;
}

impl digital::OutputPin for SimPin {
    fn set_low(&mut self) -> Result<(), Infallible> {
        self.high = false;
        Ok(())
    }
    fn set_high(&mut self) -> Result<(), Infallible> {
        self.high = true;
        Ok(())
    }
}

/// One simulated motor: PWM and the two H-bridge inputs.
pub type SimMotor = Motor<SimPwm, SimPin, SimPin>;

/// A simulated robot's firmware on its simulated HAL.
pub type SimRobotHw = Robot<SimMotor, SimMotor, SimPin>;

/// The firmware `core` on fresh simulated devices.
pub fn robot(core: RobotCore) -> SimRobotHw {
    let motor = || Motor::new(SimPwm::default(), SimPin::default(), SimPin::default());
    Robot::new(core, motor(), motor(), SimPin::default())
}

/// What an H-bridge does with a motor, read from its pins and duty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bridge {
    /// Driven at a signed duty fraction (+ forward).
    Drive(f32),
    /// Both inputs high: the motor is shorted and brakes.
    Brake,
    /// Both inputs low: the motor is disconnected and coasts.
    Coast,
}

/// The bridge state of a simulated motor.
pub fn bridge(m: &SimMotor) -> Bridge {
    let (pwm, a, b) = m.parts();
    match (a.is_high(), b.is_high()) {
        (true, false) => Bridge::Drive(pwm.fraction()),
        (false, true) => Bridge::Drive(-pwm.fraction()),
        (true, true) => Bridge::Brake,
        (false, false) => Bridge::Coast,
    }
}
