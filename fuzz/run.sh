#!/usr/bin/env bash
# Runs one fuzz target for SECONDS (default 900) from a seed corpus made here from the shared
# data (made once, in fuzz/corpus/TARGET), and prints libFuzzer's last status line.
# Usage: fuzz/run.sh TARGET [SECONDS]   (needs `cargo install cargo-fuzz`)
set -euo pipefail
cd "$(dirname "$0")"
target=$1
seconds=${2:-900}
shared=../../shared/data
corpus=corpus/$target
bin=../target/release/radar-ppi
# The first 30 datagrams to each of PORTS (a comma list) of a shared capture, in the vendor
# targets' framing: a byte giving the port's place in the list, a u16 length, the payload.
datagrams() {
    python3 - "$shared/$1.pcap.gz" "$2" <<'PY'
import gzip, struct, sys
data, ports = gzip.open(sys.argv[1]).read(), [int(p) for p in sys.argv[2].split(",")]
out, at, kept = bytearray(), 24, dict.fromkeys(ports, 0)
while at + 16 <= len(data) and min(kept.values()) < 30:
    n = struct.unpack_from("<I", data, at + 8)[0]
    frame, at = data[at + 16:at + 16 + n], at + 16 + n
    ip = frame[14:]
    if frame[12:14] != b"\x08\x00" or ip[9] != 17:
        continue
    udp = ip[(ip[0] & 15) * 4:]
    port = struct.unpack_from(">H", udp, 2)[0]
    if port in ports and kept[port] < 30:
        payload = udp[8:]
        out += bytes([ports.index(port)]) + struct.pack("<H", len(payload)) + payload
        kept[port] += 1
sys.stdout.buffer.write(out)
PY
}
seed() {
    mkdir -p "$corpus"
    [ -n "$(ls -A "$corpus")" ] && return
    local tmp
    tmp=$(mktemp -d)
    case $target in
        pcap) head -c 60000 $shared/navico/halo_and_0183.pcap >"$corpus/halo"
              gunzip -c $shared/navico/br24_davy.pcapng.gz >"$tmp/br24"
              head -c 60000 "$tmp/br24" >"$corpus/br24" ;;
        navico) head -c 17300 $shared/navico/halo_and_0183.pcap | tail -c 17168 >"$corpus/frame" ;;
        asterix) $bin convert --input $shared/navico/halo_and_0183.pcap --out "$tmp/h.ast" >/dev/null 2>&1
                 head -c 20000 "$tmp/h.ast" >"$corpus/halo" ;;
        recording) $bin record --input $shared/navico/halo_and_0183.pcap --out "$tmp/h.rppi" >/dev/null 2>&1
                   head -c 40000 "$tmp/h.rppi" >"$corpus/halo" ;;
        nmea) printf '$GPHDT,296.0,T*32\r\n$GPVTG,12.0,T,,M,5.2,N,9.6,K,A*2F\r\n$PRDID,1.2,-0.5,296.0*55\r\n' >"$corpus/lines" ;;
        mat) head -c 30000 $shared/ipix/ipix_19980205_185421.mat >"$corpus/ipix" ;;
        scenario) cp ../assets/scenarios/*.toml "$corpus/" ;;
        garmin) datagrams garmin/xhd-txon-txoff 50102,50100 >"$corpus/xhd" ;;
        raymarine) datagrams raymarine/quantum2-nz-to-1nm 2574,2566,5800 >"$corpus/quantum"
                   datagrams raymarine/rd-e120-mfd 2574,2566,5800 >"$corpus/rd" ;;
        furuno) datagrams furuno/drs4d-nxt-heading 10024,10010 >"$corpus/nxt"
                datagrams furuno/drs4w-wifi-short 10024,10010 >"$corpus/drs4w" ;;
        cli) printf 'render\0--scenario\0x.toml\0--out\0x.png\0--size\x00512' >"$corpus/render"
             printf 'doppler\0--scans\x003\0--format\0json' >"$corpus/doppler" ;;
    esac
    rm -rf "$tmp"
}
seed
RUSTC_BOOTSTRAP=1 cargo fuzz run -O "$target" "$corpus" -- -max_total_time="$seconds" -print_final_stats=1 2>&1 |
    grep -E "^#[0-9]+ *(INITED|DONE)|^Done [0-9]+ runs|stat::number_of_executed_units|ERROR|panicked" | tail -5
