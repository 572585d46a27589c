//! The command line: arguments (NUL-separated) through the same clap parser and argument
//! checks the binary runs before any work — never a panic, only a parse error or a value.
#![no_main]
use clap::Parser;
use libfuzzer_sys::fuzz_target;
use radar_ppi::cli::args::{Cli, Command, listen_for, render_config};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let args = std::iter::once("radar-ppi").chain(text.split('\0'));
    if let Ok(cli) = Cli::try_parse_from(args) {
        match cli.command {
            Command::Render(a) => {
                let _ = render_config(&a);
                let _ = listen_for(a.seconds);
                let _ = a.input.udp.as_ref().map(|e| e.0.len());
            }
            Command::Track(a) => {
                let _ = a.apply(&mut radar_ppi::engine::TrackSetup::default());
            }
            _ => {}
        }
    }
});
