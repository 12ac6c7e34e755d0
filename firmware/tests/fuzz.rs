//! A bounded fuzz of the link decoder and the whole core, checked step by step against an
//! independent model of what the firmware must do.
//!
//! Each input is a run of pieces: garbage; well-formed frames of one to five records, for this
//! robot or not, of this team or not, with new, repeated, stale or far-ahead sequence numbers;
//! frames that only the CRC rejects (a valid frame whose CRC bytes are changed, re-encoded);
//! frames with payload bits flipped; truncated frames; replays; and waits of up to 250 ms, past
//! the failsafe's 100 ms. After every piece the model says which command is in force, whether
//! the outputs may move and whether the kicker fires, and the core must agree exactly:
//! outputs move only after a valid new frame for this robot, stop within the timeout after the
//! last one, and a kick fires once for one frame and never inside the recharge lockout.
//!
//! The model knows what it sent; it never decodes bytes with proto, so a decoder that lets a
//! bad frame through is caught. `scripts/mutants.sh` checks that removing the sequence check,
//! the failsafe's trip or the CRC check makes these tests fail.
//!
//! A million inputs are kept out of the default run; `.ci/run` runs them:
//! `cargo test -p firmware --test fuzz -- --ignored`. `FUZZ_CASES` sets the count.

use firmware::{
    Duration, Instant, Outputs, RobotConfig, RobotCore, failsafe::DEFAULT_TIMEOUT, kicker::KickerConfig,
};
use proptest::{
    prelude::*,
    test_runner::{Config, RngSeed, TestRunner},
};
use proto::{CommandFlags, CommandFrame, RobotCommand, downlink, framing};

const ME: u8 = 3;
const TEAM: u8 = 1;

/// Which sequence number a frame carries, relative to the sender's counter.
#[derive(Debug, Clone, Copy)]
enum Seq {
    /// The next one.
    Next,
    /// One already used, `k` back (0: the last one sent).
    Stale(u16),
    /// Far ahead (a restarted or lossy sender): the counter moves on by `k`.
    Ahead(u16),
}

#[derive(Debug, Clone)]
enum Piece {
    Garbage(Vec<u8>),
    /// A well-formed frame: its records (distinct ids, this robot's among them or not), of this
    /// team or not.
    Frame {
        my_team: bool,
        records: Vec<RobotCommand>,
        seq: Seq,
    },
    /// A new frame for this robot whose CRC bytes are changed (xor `flip`), re-encoded: only the
    /// CRC rejects it.
    BadCrc {
        cmd: RobotCommand,
        flip: u16,
    },
    /// A new frame for this robot with one to three payload bits flipped.
    Corrupt {
        cmd: RobotCommand,
        bits: Vec<usize>,
    },
    /// A new frame for this robot cut short on the wire.
    Truncated {
        cmd: RobotCommand,
        keep: usize,
    },
    /// The last well-formed frame sent, again.
    Replay,
    /// Nothing for this long, ms.
    Wait(u32),
}

fn arb_cmd(id: u8) -> impl Strategy<Value = RobotCommand> {
    (any::<i16>(), any::<i16>(), any::<u8>(), 0u8..4).prop_map(move |(l, r, k, f)| RobotCommand {
        robot_id: id,
        v_left_mm_s: l,
        v_right_mm_s: r,
        kick_power: k,
        flags: CommandFlags::from_bits(f).unwrap_or_default(),
    })
}

/// One to five records with distinct ids out of 0..8 (this robot is 3).
fn arb_records() -> impl Strategy<Value = Vec<RobotCommand>> {
    proptest::sample::subsequence((0u8..8).collect::<Vec<_>>(), 1..=5)
        .prop_shuffle()
        .prop_flat_map(|ids| ids.into_iter().map(arb_cmd).collect::<Vec<_>>())
}

fn arb_seq() -> impl Strategy<Value = Seq> {
    prop_oneof![
        6 => Just(Seq::Next),
        2 => (0u16..40).prop_map(Seq::Stale),
        1 => (1u16..0x7000).prop_map(Seq::Ahead),
    ]
}

fn arb_piece() -> impl Strategy<Value = Piece> {
    prop_oneof![
        2 => proptest::collection::vec(any::<u8>(), 0..64).prop_map(Piece::Garbage),
        6 => (proptest::bool::weighted(0.85), arb_records(), arb_seq())
            .prop_map(|(my_team, records, seq)| Piece::Frame { my_team, records, seq }),
        1 => (arb_cmd(ME), 1u16..=u16::MAX).prop_map(|(cmd, flip)| Piece::BadCrc { cmd, flip }),
        1 => (arb_cmd(ME), proptest::collection::vec(0usize..1000, 1..=3)).prop_map(|(cmd, bits)| Piece::Corrupt { cmd, bits }),
        1 => (arb_cmd(ME), 0usize..16).prop_map(|(cmd, keep)| Piece::Truncated { cmd, keep }),
        1 => Just(Piece::Replay),
        2 => (0u32..=250).prop_map(Piece::Wait),
    ]
}

/// The frame's bytes without COBS: header, records, CRC.
fn raw(team: u8, seq: u16, records: &[RobotCommand]) -> Vec<u8> {
    let mut f = CommandFrame { team, seq, ..Default::default() };
    for r in records {
        f.robots.push(*r).expect("at most five");
    }
    let mut out = [0; downlink::MAX_LEN];
    let n = f.encode(&mut out).expect("distinct ids");
    out[..n].to_vec()
}

fn on_wire(raw: &[u8]) -> Vec<u8> {
    let mut out = [0; downlink::MAX_WIRE_LEN];
    let n = framing::encode(raw, &mut out).expect("fits");
    out[..n].to_vec()
}

/// What the firmware must do, from what was sent (never from decoding the bytes).
#[derive(Debug, Default)]
struct Model {
    last_seq: Option<u16>,
    last_valid: Option<Instant>,
    command: Option<RobotCommand>,
    /// Start and length of the last kick pulse.
    kick: Option<(Instant, Duration)>,
}

impl Model {
    fn live(&self, now: Instant) -> bool {
        self.last_valid.is_some_and(|t| now - t < DEFAULT_TIMEOUT)
    }

    /// A well-formed frame arrives at `now`.
    fn frame(&mut self, team: u8, seq: u16, records: &[RobotCommand], now: Instant) {
        if !self.live(now) {
            // A dead link takes the next valid frame whatever its number.
            self.last_seq = None;
        }
        if team != TEAM || self.last_seq.is_some_and(|l| !firmware::link::is_newer(seq, l)) {
            return;
        }
        self.last_seq = Some(seq);
        let Some(cmd) = records.iter().find(|r| r.robot_id == ME) else { return };
        self.last_valid = Some(now);
        self.command = Some(*cmd);
        let k = KickerConfig::DEFAULT;
        let ready = self.kick.is_none_or(|(s, _)| now - s >= k.recharge);
        if cmd.kicks() && cmd.kick_power > 0 && ready {
            let len = k.max_pulse.as_micros() * u32::from(cmd.kick_power) / 255;
            self.kick = Some((now, Duration::from_micros(len)));
        }
    }

    /// The control tick at `now`: whether the kicker fires, or `None` when the outputs must be
    /// idle.
    fn tick(&mut self, now: Instant) -> Option<bool> {
        if !self.live(now) {
            self.command = None;
            return None;
        }
        Some(self.kick.is_some_and(|(s, len)| now - s < len))
    }
}

/// The sender's next sequence number, moving it on.
fn fresh(next: &mut u16) -> u16 {
    let s = *next;
    *next = next.wrapping_add(1);
    s
}

fn run(pieces: &[Piece]) -> Result<(), TestCaseError> {
    let mut core = RobotCore::new(RobotConfig::new(ME, TEAM));
    let mut model = Model::default();
    let mut now = Instant::from_micros(0);
    let mut next = 0u16;
    let mut last_sent: Option<(u8, u16, Vec<RobotCommand>)> = None;
    prop_assert_eq!(core.tick(now), Outputs::IDLE, "moving at power-up");
    for p in pieces {
        now = now + Duration::from_millis(1);
        // What goes on the wire, and the frame it carries if it is well formed.
        let (bytes, sent) = match p {
            Piece::Garbage(g) => (g.clone(), None),
            Piece::Frame { my_team, records, seq } => {
                let seq = match *seq {
                    Seq::Next => fresh(&mut next),
                    Seq::Stale(k) => next.wrapping_sub(1 + k),
                    Seq::Ahead(k) => {
                        next = next.wrapping_add(k);
                        fresh(&mut next)
                    }
                };
                let team = if *my_team { TEAM } else { TEAM + 1 };
                (on_wire(&raw(team, seq, records)), Some((team, seq, records.clone())))
            }
            Piece::BadCrc { cmd, flip } => {
                let mut r = raw(TEAM, fresh(&mut next), &[*cmd]);
                let n = r.len();
                let crc = u16::from_le_bytes([r[n - 2], r[n - 1]]) ^ flip;
                r[n - 2..].copy_from_slice(&crc.to_le_bytes());
                (on_wire(&r), None)
            }
            Piece::Corrupt { cmd, bits } => {
                let mut r = raw(TEAM, fresh(&mut next), &[*cmd]);
                let mut seen = Vec::new();
                for &b in bits {
                    let b = b % (r.len() * 8);
                    if !seen.contains(&b) {
                        seen.push(b);
                        r[b / 8] ^= 1 << (b % 8);
                    }
                }
                (on_wire(&r), None)
            }
            Piece::Truncated { cmd, keep } => {
                let w = on_wire(&raw(TEAM, fresh(&mut next), &[*cmd]));
                (w[..(*keep).min(w.len() - 2)].to_vec(), None)
            }
            Piece::Replay => match &last_sent {
                Some((team, seq, records)) => (on_wire(&raw(*team, *seq, records)), last_sent.clone()),
                None => (Vec::new(), None),
            },
            Piece::Wait(ms) => {
                now = now + Duration::from_millis(*ms);
                (Vec::new(), None)
            }
        };
        // A delimiter first, so that a garbage tail cannot swallow the piece.
        core.on_byte(0, now);
        core.on_bytes(&bytes, now);
        core.on_byte(0, now);
        if let Some((team, seq, records)) = &sent {
            model.frame(*team, *seq, records, now);
            last_sent = sent.clone();
        }
        prop_assert_eq!(core.command().copied(), model.command, "command after {:?} at {:?}", p, now);
        let out = core.tick(now);
        match model.tick(now) {
            None => prop_assert_eq!(out, Outputs::IDLE, "moving with no live frame after {:?}", p),
            Some(kick) => prop_assert_eq!(out.kick, kick, "kicker after {:?} at {:?}", p, now),
        }
    }
    Ok(())
}

fn fuzz(cases: u32, seed: u64) {
    let config =
        Config { cases, rng_seed: RngSeed::Fixed(seed), failure_persistence: None, ..Config::default() };
    TestRunner::new(config)
        .run(&proptest::collection::vec(arb_piece(), 1..12), |pieces| run(&pieces))
        .unwrap_or_else(|e| panic!("{e}"));
}

#[test]
#[ignore = "a million inputs: run with --ignored (as .ci/run does)"]
fn a_million_inputs_agree_with_the_model_at_every_step() {
    let cases: u32 = std::env::var("FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let started = std::time::Instant::now();
    fuzz(cases, 1999);
    println!("fuzz: {cases} inputs in {:.1} s", started.elapsed().as_secs_f64());
}

#[test]
fn a_few_thousand_inputs_in_the_default_run() {
    fuzz(5000, 7);
}
