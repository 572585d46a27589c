//! Readers of recorded and live data: libpcap captures (`pcap`), Navico spoke frames
//! (`navico`), NMEA 0183 heading (`nmea`), MATLAB 5 MAT files for the IPIX record (`mat`).

pub mod bench;
pub mod mat;
pub mod navico;
pub mod nmea;
pub mod pcap;
