//! Real inputs. Readers: libpcap captures (`pcap`), Navico spoke frames (`navico`), Garmin
//! (`garmin`), Raymarine (`raymarine`) and Furuno (`furuno`) spokes and reports, ASTERIX
//! CAT240 radar video (`asterix`), NMEA 0183 heading, velocity and attitude (`nmea`), radar-ppi
//! recordings (`recording`), live UDP (`udp`), MATLAB 5 MAT files for the IPIX record (`mat`).
//! Each becomes the same time-ordered `event::Event` stream: `decoder` turns datagrams into
//! events, `input` opens any file by its content.

/// The event stream every input becomes (it lives in the core, `crate::event`).
pub use crate::event;
pub mod asterix;
pub mod bench;
pub mod capture;
mod capture_records;
pub mod convert;
pub mod decoder;
pub(crate) mod furuno;
pub(crate) mod garmin;
pub mod input;
pub mod mat;
pub mod navico;
pub mod nmea;
pub mod pcap;
pub(crate) mod raymarine;
pub mod recording;
pub mod udp;
pub mod vendor;
