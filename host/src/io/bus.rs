//! The process bus: iceoryx2 publish/subscribe between the stages of match day (vision, brain,
//! radio), each its own process (`cmunited node vision|brain|radio`) on one machine, zero-copy
//! through shared memory. The messages are proto's plain data ([`DetectionFrame`],
//! [`CommandSet`], [`GameState`]), one service each, named `<prefix>/<topic>` so that two stacks
//! on one machine do not meet. The bus is one more [`DetectionSource`] and [`CommandSink`]: a
//! stage runs the same code on it as in one process.
//!
//! A stage that dies and starts again is picked up again: a subscriber takes samples from
//! whichever publisher the service has now. What a process that died left behind in shared
//! memory is removed when the next node opens the bus ([`Bus::open`]).

use core::time::Duration;
use std::fmt::Debug;

use iceoryx2::prelude::*;
use proto::msg::{CommandSet, DetectionFrame, GameState, TelemetryReport};

use super::{
    camera::SourceError,
    sink::{CommandSink, SinkError, SinkReport},
    source::DetectionSource,
    view::FieldView,
};

/// The prefix of the services' names unless configured otherwise.
pub const DEFAULT_PREFIX: &str = "cmunited";

/// How often a waiting stage looks for a message (and for Ctrl-C).
const POLL: Duration = Duration::from_millis(1);

/// Samples a subscriber keeps when it falls behind (the oldest go first).
const BUFFER: usize = 4;

/// Publishers a service takes: a stage and the one started to replace it, while the old one's
/// port is not yet cleaned up.
const PUBLISHERS: usize = 4;

/// Subscribers a service takes (a stage, a logger, a viewer, a test).
const SUBSCRIBERS: usize = 8;

/// A message that travels on the bus: plain data, one service.
pub trait Topic: Debug + ZeroCopySend + Copy + 'static {
    /// The service's name after the prefix.
    const NAME: &'static str;
}

impl Topic for DetectionFrame {
    const NAME: &'static str = "detections";
}

impl Topic for CommandSet {
    const NAME: &'static str = "commands";
}

/// Published by `node referee` (an operator's calls), read by `node brain --referee bus`.
impl Topic for GameState {
    const NAME: &'static str = "game";
}

/// What the robots reported, published by the radio stage as it hears it; the brain stage's
/// sink ([`BusCommands`]) hands it to the log.
impl Topic for TelemetryReport {
    const NAME: &'static str = "telemetry";
}

/// What went wrong on the bus.
#[derive(Debug, thiserror::Error)]
#[error("process bus, {what}: {reason}")]
pub struct BusError {
    what: String,
    reason: String,
}

fn failed(what: impl Into<String>) -> impl FnOnce(&dyn Debug) -> BusError {
    let what = what.into();
    move |e| BusError { what, reason: format!("{e:?}") }
}

/// This process's node on the bus.
#[derive(Debug)]
pub struct Bus {
    node: Node<ipc::Service>,
    prefix: String,
}

impl Bus {
    /// Opens the bus as node `name` under `prefix`, after removing what nodes whose processes
    /// died left behind (returned: how many).
    ///
    /// # Errors
    /// A name iceoryx2 refuses, or shared memory it cannot set up.
    pub fn open(name: &str, prefix: &str) -> Result<(Self, usize), BusError> {
        let cleaned = Self::remove_dead_nodes()?;
        let node_name = NodeName::new(name).map_err(|e| failed(format!("node name {name:?}"))(&e))?;
        let node = NodeBuilder::new()
            .name(&node_name)
            .signal_handling_mode(SignalHandlingMode::HandleTerminationRequests)
            .create::<ipc::Service>()
            .map_err(|e| failed(format!("node {name:?}"))(&e))?;
        Ok((Self { node, prefix: prefix.to_string() }, cleaned))
    }

    /// Removes the resources of nodes whose processes died; how many there were.
    ///
    /// # Errors
    /// The nodes could not be listed.
    pub fn remove_dead_nodes() -> Result<usize, BusError> {
        let mut cleaned = 0;
        Node::<ipc::Service>::list(Config::global_config(), |state| {
            if let NodeState::Dead(view) = state
                && view.try_remove_stale_resources().is_ok()
            {
                cleaned += 1;
            }
            CallbackProgression::Continue
        })
        .map_err(|e| failed("listing nodes")(&e))?;
        Ok(cleaned)
    }

    /// The service `<prefix>/<topic>` as every stage opens it, and its name (iceoryx2 opens
    /// fixed-size and slice payloads by different calls, so each caller makes the last).
    fn service<P: Debug + IceoryxSend + ZeroCopySend + ?Sized + 'static>(
        &self,
        topic: &str,
    ) -> Result<(iceoryx2::service::builder::publish_subscribe::Builder<P, (), ipc::Service>, String), BusError>
    {
        let name = format!("{}/{topic}", self.prefix);
        let service_name =
            ServiceName::new(&name).map_err(|e| failed(format!("service name {name:?}"))(&e))?;
        let builder = self
            .node
            .service_builder(&service_name)
            .publish_subscribe::<P>()
            .max_publishers(PUBLISHERS)
            .max_subscribers(SUBSCRIBERS)
            .subscriber_max_buffer_size(BUFFER)
            .history_size(0)
            .enable_safe_overflow(true);
        Ok((builder, name))
    }

    fn fixed<T: Topic>(
        &self,
    ) -> Result<iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>, BusError>
    {
        let (builder, name) = self.service::<T>(T::NAME)?;
        builder.open_or_create().map_err(|e| failed(format!("service {name:?}"))(&e))
    }

    fn views(
        &self,
    ) -> Result<
        iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, [u8], ()>,
        BusError,
    > {
        let (builder, name) = self.service::<[u8]>(VIEW_TOPIC)?;
        builder.open_or_create().map_err(|e| failed(format!("service {name:?}"))(&e))
    }

    /// A publisher of `T`.
    ///
    /// # Errors
    /// The service could not be opened, or has no room for another publisher.
    pub fn publisher<T: Topic>(&self) -> Result<Publisher<T>, BusError> {
        let port = self.fixed::<T>()?.publisher_builder().create().map_err(|e| failed(T::NAME)(&e))?;
        Ok(Publisher { port })
    }

    /// A subscriber to `T`.
    ///
    /// # Errors
    /// The service could not be opened, or has no room for another subscriber.
    pub fn subscriber<T: Topic>(&self) -> Result<Subscriber<T>, BusError> {
        let port = self.fixed::<T>()?.subscriber_builder().create().map_err(|e| failed(T::NAME)(&e))?;
        Ok(Subscriber { port })
    }

    /// A publisher of the brain's pictures ([`FieldView`]s, for the viewer).
    ///
    /// # Errors
    /// The service could not be opened, or has no room for another publisher.
    pub fn view_publisher(&self) -> Result<ViewPublisher, BusError> {
        let port = self
            .views()?
            .publisher_builder()
            .initial_max_slice_len(MAX_VIEW_BYTES)
            .create()
            .map_err(|e| failed(VIEW_TOPIC)(&e))?;
        Ok(ViewPublisher { port })
    }

    /// A subscriber to the brain's pictures.
    ///
    /// # Errors
    /// The service could not be opened, or has no room for another subscriber.
    pub fn view_subscriber(&self) -> Result<ViewSubscriber, BusError> {
        let port = self.views()?.subscriber_builder().create().map_err(|e| failed(VIEW_TOPIC)(&e))?;
        Ok(ViewSubscriber { port })
    }

    /// Waits `d` (for messages to come); false once the process was asked to stop (Ctrl-C,
    /// SIGTERM).
    pub fn wait(&self, d: Duration) -> bool {
        self.node.wait(d).is_ok()
    }
}

/// Sends `T` on the bus.
#[derive(Debug)]
pub struct Publisher<T: Topic> {
    port: iceoryx2::port::publisher::Publisher<ipc::Service, T, ()>,
}

impl<T: Topic> Publisher<T> {
    /// Publishes one message to every subscriber.
    ///
    /// # Errors
    /// Shared memory refused it.
    pub fn send(&self, message: T) -> Result<(), BusError> {
        self.port.send_copy(message).map(|_| ()).map_err(|e| failed(T::NAME)(&e))
    }
}

/// Takes `T` off the bus.
#[derive(Debug)]
pub struct Subscriber<T: Topic> {
    port: iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>,
}

impl<T: Topic> Subscriber<T> {
    /// The next message, if one has come.
    ///
    /// # Errors
    /// Shared memory failed.
    pub fn receive(&self) -> Result<Option<T>, BusError> {
        self.port.receive().map(|s| s.map(|s| *s)).map_err(|e| failed(T::NAME)(&e))
    }

    /// The next message, waiting for it on `bus`; `None` once the process was asked to stop.
    ///
    /// # Errors
    /// Shared memory failed.
    pub fn next(&self, bus: &Bus) -> Result<Option<T>, BusError> {
        // Asked to stop is looked at first, so that a steady stream cannot hold a stage up.
        if !bus.wait(Duration::ZERO) {
            return Ok(None);
        }
        loop {
            if let Some(m) = self.receive()? {
                return Ok(Some(m));
            }
            if !bus.wait(POLL) {
                return Ok(None);
            }
        }
    }
}

/// The service of the brain's pictures after the prefix: each tick's [`FieldView`] as JSON text
/// (the one message that is not plain data: it is for eyes, not for the loop).
pub const VIEW_TOPIC: &str = "view";

/// The longest view the bus carries, bytes (5 v 5 with the ball's path is about 3 kB).
pub const MAX_VIEW_BYTES: usize = 64 * 1024;

/// Sends the brain's pictures.
#[derive(Debug)]
pub struct ViewPublisher {
    port: iceoryx2::port::publisher::Publisher<ipc::Service, [u8], ()>,
}

impl ViewPublisher {
    /// Publishes `view`.
    ///
    /// # Errors
    /// It is longer than [`MAX_VIEW_BYTES`], or shared memory refused it.
    pub fn send(&self, view: &FieldView) -> Result<(), BusError> {
        let text = serde_json::to_vec(view).map_err(|e| failed(VIEW_TOPIC)(&e))?;
        if text.len() > MAX_VIEW_BYTES {
            return Err(BusError {
                what: VIEW_TOPIC.into(),
                reason: format!("a view of {} bytes, more than {MAX_VIEW_BYTES}", text.len()),
            });
        }
        let mut sample = self.port.loan_slice(text.len()).map_err(|e| failed(VIEW_TOPIC)(&e))?;
        sample.payload_mut().copy_from_slice(&text);
        sample.send().map(|_| ()).map_err(|e| failed(VIEW_TOPIC)(&e))
    }
}

/// Takes the brain's pictures off the bus.
#[derive(Debug)]
pub struct ViewSubscriber {
    port: iceoryx2::port::subscriber::Subscriber<ipc::Service, [u8], ()>,
}

impl ViewSubscriber {
    /// The newest view that has come since the last call (older ones are dropped: a viewer
    /// draws only the latest), as JSON text; `None` when none has come.
    ///
    /// # Errors
    /// Shared memory failed, or a message is not UTF-8 JSON.
    pub fn latest(&self) -> Result<Option<String>, BusError> {
        let mut latest = None;
        while let Some(sample) = self.port.receive().map_err(|e| failed(VIEW_TOPIC)(&e))? {
            latest = Some(sample.payload().to_vec());
        }
        let Some(bytes) = latest else { return Ok(None) };
        serde_json::from_slice::<serde::de::IgnoredAny>(&bytes).map_err(|e| failed(VIEW_TOPIC)(&e))?;
        String::from_utf8(bytes).map(Some).map_err(|e| failed(VIEW_TOPIC)(&e))
    }
}

/// The bus as the brain's source of detection frames: each frame as it comes (the loop waits
/// for it); none once the process is asked to stop.
#[derive(Debug)]
pub struct BusDetections<'a> {
    bus: &'a Bus,
    frames: Subscriber<DetectionFrame>,
}

impl<'a> BusDetections<'a> {
    /// Subscribes to the detections on `bus`.
    ///
    /// # Errors
    /// See [`Bus::subscriber`].
    pub fn new(bus: &'a Bus) -> Result<Self, BusError> {
        Ok(Self { bus, frames: bus.subscriber()? })
    }
}

impl DetectionSource for BusDetections<'_> {
    fn next_detections(&mut self) -> Result<Option<DetectionFrame>, SourceError> {
        self.frames
            .next(self.bus)
            .map_err(|e| SourceError::Capture { device: "process bus".into(), reason: e.to_string() })
    }
}

/// The bus as the brain's command sink: each tick's commands published for the radio stage,
/// and what the robots reported since the last tick (the radio stage publishes it) in the
/// tick's report, as a radio in this process would give it.
#[derive(Debug)]
pub struct BusCommands {
    commands: Publisher<CommandSet>,
    telemetry: Subscriber<TelemetryReport>,
}

impl BusCommands {
    /// A publisher of commands on `bus`, and a subscriber of the robots' reports.
    ///
    /// # Errors
    /// See [`Bus::publisher`].
    pub fn new(bus: &Bus) -> Result<Self, BusError> {
        Ok(Self { commands: bus.publisher()?, telemetry: bus.subscriber()? })
    }
}

impl CommandSink for BusCommands {
    fn send(&mut self, commands: &CommandSet) -> Result<SinkReport, SinkError> {
        let link = |e: BusError| SinkError::Link { link: "process bus".into(), reason: e.to_string() };
        self.commands.send(*commands).map_err(link)?;
        let mut report = SinkReport::default();
        while let Some(heard) = self.telemetry.receive().map_err(link)? {
            match heard.telemetry() {
                // The latest of each robot, as the serial radio keeps it.
                Ok(t) => {
                    match report.telemetry.iter_mut().find(|o| (o.team, o.robot_id) == (t.team, t.robot_id)) {
                        Some(old) => *old = t,
                        None => {
                            let _ = report.telemetry.push(t);
                        }
                    }
                }
                Err(e) => tracing::warn!("process bus: a robot's report refused: {e}"),
            }
        }
        Ok(report)
    }
}
