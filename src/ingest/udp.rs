//! Live input over UDP: Navico spoke multicast, ASTERIX, NMEA broadcast. Each endpoint is
//! listened to on its own thread; datagrams arrive, stamped with their receive time, on one
//! channel, and go through the same `Decoder` as a capture's.
//!
//! A multicast group is joined on the interface given (by its IPv4 address; 127.0.0.1 for
//! loopback tests), and the socket is bound to the group's address (on Unix), so only what
//! is sent to that group arrives — not unicast to the same port, nor other groups. A unicast
//! endpoint is bound to its own address. Sockets are opened (through `socket2`, so this
//! builds on Linux, macOS and Windows alike) with SO_REUSEADDR, so radar-ppi can listen
//! beside another chart plotter on the same group and port. (A unicast endpoint of address
//! 0.0.0.0 stays bound to every address: NMEA broadcast reaches only such a socket.)
//!
//! Two losses are counted: datagrams the reader fell behind on (the queue was full), and —
//! on Linux — datagrams the kernel dropped because a socket's receive buffer was full, read
//! when asked from each socket's own line in /proc/net/udp (its `drops` column: what
//! SO_RXQ_OVFL reports, without raw `recvmsg` control messages). Elsewhere that count is 0.

use socket2::{Domain, Protocol, SockAddr, Socket, Type};
use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// A datagram as received.
pub struct Received {
    /// When it arrived, Unix seconds.
    pub time_s: f64,
    /// The endpoint it arrived on: the stream it belongs to.
    pub endpoint: SocketAddrV4,
    /// The UDP payload.
    pub payload: Vec<u8>,
}

/// Every endpoint's socket failed: nothing more can arrive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Closed;

/// Listens on some endpoints until dropped.
pub struct Listener {
    rx: Receiver<Received>,
    stop: Arc<AtomicBool>,
    dropped: Arc<AtomicU64>,
    /// The sockets' inodes, naming their lines in /proc/net/udp (Linux).
    inodes: Vec<u64>,
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// Receive buffer asked for: a HALO sends ~2.7 MB/s of spokes in bursts.
const RECEIVE_BUFFER: usize = 8 << 20;
/// Largest UDP payload.
const MAX_DATAGRAM: usize = 65_536;
/// Datagrams waiting for the reader at most (about 5 s of a HALO's spoke frames): a reader
/// that falls further behind loses the newest, counted, instead of memory growing.
const QUEUED: usize = 1024;

impl Listener {
    /// Binds each endpoint (joining it on `interface` when it is a multicast group).
    pub fn open(endpoints: &[SocketAddrV4], interface: Ipv4Addr) -> Result<Self, String> {
        let (tx, rx) = sync_channel(QUEUED);
        let stop = Arc::new(AtomicBool::new(false));
        let dropped = Arc::new(AtomicU64::new(0));
        let mut inodes = Vec::new();
        for &endpoint in endpoints {
            let socket = match bind_shared(endpoint, interface) {
                Ok(s) => s,
                Err(e) => {
                    // The endpoints opened before this one stop listening too.
                    stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            };
            socket.set_read_timeout(Some(Duration::from_millis(100))).map_err(|e| e.to_string())?;
            inodes.extend(socket_inode(&socket));
            let tx: SyncSender<Received> = tx.clone();
            let (stop, dropped) = (stop.clone(), dropped.clone());
            std::thread::spawn(move || {
                let mut buf = vec![0u8; MAX_DATAGRAM];
                // The read timeout lets the thread notice that the listener is gone.
                while !stop.load(Ordering::Relaxed) {
                    match socket.recv_from(&mut buf) {
                        Ok((n, _)) => {
                            let received = Received { time_s: now_s(), endpoint, payload: buf[..n].to_vec() };
                            match tx.try_send(received) {
                                Ok(()) => {}
                                Err(TrySendError::Full(_)) => {
                                    dropped.fetch_add(1, Ordering::Relaxed);
                                }
                                Err(TrySendError::Disconnected(_)) => return,
                            }
                        }
                        Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {
                        }
                        Err(_) => return,
                    }
                }
            });
        }
        Ok(Listener { rx, stop, dropped, inodes })
    }

    /// Datagrams lost because the reader fell behind.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Datagrams the kernel dropped so far, all endpoints together (Linux; 0 elsewhere).
    pub fn kernel_dropped(&self) -> u64 {
        if self.inodes.is_empty() {
            return 0;
        }
        let table = read_proc_net_udp();
        self.inodes.iter().filter_map(|&inode| proc_net_udp_drops(inode, &table)).sum()
    }

    /// The next datagram, waiting at most `timeout`; `Err` once every endpoint's socket has
    /// failed (nothing more can arrive).
    pub fn next(&self, timeout: Duration) -> Result<Option<Received>, Closed> {
        match self.rx.recv_timeout(timeout) {
            Ok(r) => Ok(Some(r)),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Ok(None),
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Err(Closed),
        }
    }
}

fn now_s() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// A UDP socket for the endpoint, with SO_REUSEADDR and a large receive buffer set before
/// bind as the kernel requires; a group is joined on `interface`.
fn bind_shared(endpoint: SocketAddrV4, interface: Ipv4Addr) -> Result<UdpSocket, String> {
    let fail = |what: &str, e: std::io::Error| format!("{endpoint}: {what}: {e}");
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).map_err(|e| fail("socket", e))?;
    socket.set_reuse_address(true).map_err(|e| fail("SO_REUSEADDR", e))?;
    // A smaller buffer than asked for is what the system allows; not an error.
    let _ = socket.set_recv_buffer_size(RECEIVE_BUFFER);
    let group = endpoint.ip().is_multicast();
    // Windows cannot bind a group's address; there the interface's stands in.
    let bind_ip = match (group, cfg!(windows)) {
        (true, true) => interface,
        _ => *endpoint.ip(),
    };
    let address = SockAddr::from(SocketAddrV4::new(bind_ip, endpoint.port()));
    socket.bind(&address).map_err(|e| fail("bind", e))?;
    if group {
        socket
            .join_multicast_v4(endpoint.ip(), &interface)
            .map_err(|e| fail(&format!("joining the group on {interface}"), e))?;
    }
    Ok(socket.into())
}

/// A socket for sending to multicast groups out of `interface` (loopback included), with
/// multicast loop on so listeners on this host hear it.
pub fn multicast_sender(interface: Ipv4Addr) -> std::io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.bind(&SockAddr::from(SocketAddrV4::new(interface, 0)))?;
    socket.set_multicast_loop_v4(true)?;
    socket.set_multicast_if_v4(&interface)?;
    Ok(socket.into())
}

#[cfg(target_os = "linux")]
fn socket_inode(socket: &UdpSocket) -> Option<u64> {
    use std::os::unix::fs::MetadataExt;
    use std::os::unix::io::AsRawFd;
    std::fs::metadata(format!("/proc/self/fd/{}", socket.as_raw_fd())).ok().map(|m| m.ino())
}

#[cfg(not(target_os = "linux"))]
fn socket_inode(_: &UdpSocket) -> Option<u64> {
    None
}

fn read_proc_net_udp() -> String {
    std::fs::read_to_string("/proc/net/udp").unwrap_or_default()
}

/// The `drops` column of the /proc/net/udp line whose inode (column 10) is `inode`.
fn proc_net_udp_drops(inode: u64, table: &str) -> Option<u64> {
    table.lines().skip(1).find_map(|line| {
        let fields: Vec<&str> = line.split_whitespace().collect();
        (fields.get(9)?.parse::<u64>().ok()? == inode).then(|| fields.last()?.parse().ok())?
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drops_column_of_this_sockets_line_is_read() {
        let table = "  sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  timeout inode ref pointer drops\n\
            \x20 1: 0100007F:0035 00000000:0000 07 00000000:00000000 00:00000000 00000000   101        0 18826 2 0000000000000000 0\n\
            \x20 2: 340706EC:1A16 00000000:0000 07 00000000:00000000 00:00000000 00000000     0        0 77123 2 0000000000000000 42\n";
        assert_eq!(proc_net_udp_drops(77123, table), Some(42));
        assert_eq!(proc_net_udp_drops(18826, table), Some(0));
        assert_eq!(proc_net_udp_drops(5, table), None);
    }

    /// A socket whose small receive buffer overflows (nobody reads it): the kernel's drops
    /// are counted, as the listener's summary reports them.
    #[cfg(target_os = "linux")]
    #[test]
    fn datagrams_the_kernel_dropped_are_counted() {
        let socket = bind_shared("127.0.0.1:0".parse().unwrap(), Ipv4Addr::LOCALHOST).unwrap();
        socket2::SockRef::from(&socket).set_recv_buffer_size(4096).unwrap();
        let inode = socket_inode(&socket).expect("the socket's inode");
        assert_eq!(proc_net_udp_drops(inode, &read_proc_net_udp()), Some(0));
        let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
        for _ in 0..200 {
            sender.send_to(&[0u8; 1000], socket.local_addr().unwrap()).unwrap();
        }
        // The buffer holds a few datagrams; the rest were dropped.
        let drops = proc_net_udp_drops(inode, &read_proc_net_udp()).unwrap();
        assert!(drops > 150, "{drops}");
    }
}
