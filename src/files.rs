//! Whole-file reads with a stated cap, for the few inputs that must be read whole (a scenario,
//! a ship model): a file over the cap — or one that never ends, such as `/dev/zero` — is
//! refused with a clear error before it can fill memory. Streams are read as they go instead
//! (`ingest::input`).

use std::io::Read;
use std::path::Path;

/// A text file of at most `limit` bytes; a longer one is refused, naming the file.
pub(crate) fn read_capped(path: &Path, limit: u64) -> Result<String, String> {
    let name = path.display();
    let file = std::fs::File::open(path).map_err(|e| format!("{name}: {e}"))?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("{name}: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("{name}: larger than {limit} bytes, more than a file of this kind can be"));
    }
    String::from_utf8(bytes).map_err(|_| format!("{name}: not UTF-8 text"))
}
