//! Live input over UDP: Navico spoke multicast, ASTERIX, NMEA broadcast. Each endpoint is
//! listened to on its own thread; datagrams arrive, stamped with their receive time, on one
//! channel, and go through the same `Decoder` as a capture's.
//!
//! A multicast group is joined on the interface given (by its IPv4 address; 127.0.0.1 for
//! loopback tests). Sockets are opened with SO_REUSEADDR, so radar-ppi can listen beside
//! another chart plotter on the same group and port.

use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::os::fd::FromRawFd;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// A datagram as received.
pub struct Received {
    pub time_s: f64,
    pub payload: Vec<u8>,
}

/// Endpoints parsed from `GROUP:PORT[,GROUP:PORT…]`.
pub fn parse_endpoints(text: &str) -> Result<Vec<SocketAddrV4>, String> {
    text.split(',')
        .map(|p| p.trim().parse::<SocketAddrV4>().map_err(|e| format!("{p}: {e} (expected ADDRESS:PORT)")))
        .collect()
}

/// Listens on some endpoints until dropped.
pub struct Listener {
    rx: Receiver<Received>,
    stop: Arc<AtomicBool>,
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// Receive buffer asked for: a HALO sends ~2.7 MB/s of spokes in bursts.
const RECEIVE_BUFFER: libc::c_int = 8 << 20;
/// Largest UDP payload.
const MAX_DATAGRAM: usize = 65_536;

impl Listener {
    /// Binds each endpoint (joining it on `interface` when it is a multicast group).
    pub fn open(endpoints: &[SocketAddrV4], interface: Ipv4Addr) -> Result<Self, String> {
        let (tx, rx) = channel();
        let stop = Arc::new(AtomicBool::new(false));
        for &endpoint in endpoints {
            let socket = bind_shared(endpoint).map_err(|e| format!("{endpoint}: {e}"))?;
            if endpoint.ip().is_multicast() {
                socket
                    .join_multicast_v4(endpoint.ip(), &interface)
                    .map_err(|e| format!("{endpoint}: joining the group on {interface}: {e}"))?;
            }
            socket.set_read_timeout(Some(Duration::from_millis(100))).map_err(|e| e.to_string())?;
            let tx: Sender<Received> = tx.clone();
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut buf = vec![0u8; MAX_DATAGRAM];
                // The read timeout lets the thread notice that the listener is gone.
                while !stop.load(Ordering::Relaxed) {
                    match socket.recv_from(&mut buf) {
                        Ok((n, _)) => {
                            if tx.send(Received { time_s: now_s(), payload: buf[..n].to_vec() }).is_err() {
                                return;
                            }
                        }
                        Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {
                        }
                        Err(_) => return,
                    }
                }
            });
        }
        Ok(Listener { rx, stop })
    }

    /// The next datagram, waiting at most `timeout`.
    pub fn next(&self, timeout: Duration) -> Option<Received> {
        self.rx.recv_timeout(timeout).ok()
    }
}

fn now_s() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// A UDP socket bound to the endpoint's port (on every address for a group) with
/// SO_REUSEADDR and a large receive buffer, set before bind as the kernel requires.
fn bind_shared(endpoint: SocketAddrV4) -> std::io::Result<UdpSocket> {
    let bind_ip = if endpoint.ip().is_multicast() { Ipv4Addr::UNSPECIFIED } else { *endpoint.ip() };
    // SAFETY: plain socket calls on a descriptor this function owns until it is wrapped.
    unsafe {
        let fd = libc::socket(libc::AF_INET, libc::SOCK_DGRAM | libc::SOCK_CLOEXEC, 0);
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        let socket = UdpSocket::from_raw_fd(fd);
        let one: libc::c_int = 1;
        let set = |name, value: &libc::c_int| {
            libc::setsockopt(
                fd,
                libc::SOL_SOCKET,
                name,
                value as *const libc::c_int as *const libc::c_void,
                size_of::<libc::c_int>() as libc::socklen_t,
            )
        };
        if set(libc::SO_REUSEADDR, &one) != 0 {
            return Err(std::io::Error::last_os_error());
        }
        // A smaller buffer than asked for is what the system allows; not an error.
        set(libc::SO_RCVBUF, &RECEIVE_BUFFER);
        let addr = libc::sockaddr_in {
            sin_family: libc::AF_INET as libc::sa_family_t,
            sin_port: endpoint.port().to_be(),
            sin_addr: libc::in_addr { s_addr: u32::from_ne_bytes(bind_ip.octets()) },
            sin_zero: [0; 8],
        };
        if libc::bind(
            fd,
            &addr as *const libc::sockaddr_in as *const libc::sockaddr,
            size_of::<libc::sockaddr_in>() as libc::socklen_t,
        ) != 0
        {
            return Err(std::io::Error::last_os_error());
        }
        Ok(socket)
    }
}

/// A socket for sending to multicast groups out of `interface` (loopback included), with
/// multicast loop on so listeners on this host hear it.
pub fn multicast_sender(interface: Ipv4Addr) -> std::io::Result<UdpSocket> {
    let socket = UdpSocket::bind((interface, 0))?;
    socket.set_multicast_loop_v4(true)?;
    let addr = libc::in_addr { s_addr: u32::from_ne_bytes(interface.octets()) };
    // SAFETY: setsockopt on a live socket with a correctly sized in_addr.
    let rc = unsafe {
        use std::os::fd::AsRawFd;
        libc::setsockopt(
            socket.as_raw_fd(),
            libc::IPPROTO_IP,
            libc::IP_MULTICAST_IF,
            &addr as *const libc::in_addr as *const libc::c_void,
            size_of::<libc::in_addr>() as libc::socklen_t,
        )
    };
    if rc != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(socket)
}
