//! Reading a user's text file (a TOML config, a floor CSV) so that a hostile one gets a clear
//! error in bounded memory and time: a file over its size limit is refused by its metadata
//! before a byte is read (and a special file that reports no size, by reading at most one byte
//! past the limit); invalid UTF-8 is refused naming the line, column and byte offset; a UTF-8
//! byte-order mark is dropped (CRLF line ends are left to the parsers, which read them).

use std::io::Read;
use std::path::Path;

/// The largest TOML config file read: 1 MiB (every key of the model, scenario, numerics and
/// sensors, with comments, is under 10 KiB).
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// The largest floor CSV read: 64 MiB (a 1,000,000-sample record, the most a table holds, is
/// under 40 MiB at full f64 precision).
pub const MAX_FLOOR_CSV_BYTES: u64 = 64 << 20;

/// Why a text file was not read; the message names the file (`what` says which kind it is).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TextFileError {
    #[error("{what} {file}: cannot read: {why}")]
    Io { what: &'static str, file: String, why: String },
    #[error("{what} {file}: {size} bytes is larger than the limit of {limit} bytes ({} MiB); refused before reading", limit >> 20)]
    TooLarge { what: &'static str, file: String, size: u64, limit: u64 },
    #[error("{what} {file}: line {line}, column {column} (byte offset {offset}): invalid UTF-8 (the file must be UTF-8 text)")]
    NotUtf8 { what: &'static str, file: String, line: usize, column: usize, offset: usize },
}

/// 1-based line and column (in bytes) of byte `offset` of `bytes`.
pub fn line_col(bytes: &[u8], offset: usize) -> (usize, usize) {
    let before = &bytes[..offset.min(bytes.len())];
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let col = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
    (line, col)
}

/// The file's text, without a leading UTF-8 byte-order mark. `what` names the kind of file in
/// errors ("config file", "floor CSV"); `limit` is its size limit in bytes.
pub fn read_text(path: &Path, what: &'static str, limit: u64) -> Result<String, TextFileError> {
    let file = path.display().to_string();
    let io = |e: std::io::Error| TextFileError::Io { what, file: file.clone(), why: e.to_string() };
    let f = std::fs::File::open(path).map_err(io)?;
    let size = f.metadata().map_err(io)?.len();
    if size > limit {
        return Err(TextFileError::TooLarge { what, file, size, limit });
    }
    // A FIFO or a device reports 0 bytes: read at most one byte past the limit.
    let mut bytes = Vec::with_capacity(size as usize);
    f.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(TextFileError::TooLarge { what, file, size: bytes.len() as u64, limit });
    }
    let bom = if bytes.starts_with(b"\xEF\xBB\xBF") { 3 } else { 0 };
    match String::from_utf8(bytes) {
        Ok(mut text) => {
            text.drain(..bom);
            Ok(text)
        }
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let (line, column) = line_col(e.as_bytes(), offset);
            Err(TextFileError::NotUtf8 { what, file, line, column, offset })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("seat_config_textfile_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn bom_dropped_crlf_kept_bad_utf8_located() {
        assert_eq!(read_text(&tmp("bom", b"\xEF\xBB\xBFa\r\nb\r\n"), "f", 100).unwrap(), "a\r\nb\r\n");
        let e = read_text(&tmp("bad", b"ok\nstill ok\nab\xFFc\n"), "floor CSV", 100).unwrap_err();
        assert_eq!(
            e,
            TextFileError::NotUtf8 { what: "floor CSV", file: tmp("bad", b"").display().to_string(), line: 3, column: 3, offset: 14 }
        );
    }

    #[test]
    fn too_large_is_refused_by_metadata() {
        let p = tmp("big", b"");
        std::fs::File::options().write(true).open(&p).unwrap().set_len(1 << 30).unwrap();
        let t = std::time::Instant::now();
        let e = read_text(&p, "floor CSV", MAX_FLOOR_CSV_BYTES).unwrap_err().to_string();
        assert!(t.elapsed().as_millis() < 100, "{:?}", t.elapsed());
        assert!(e.contains("1073741824 bytes is larger than the limit of 67108864 bytes (64 MiB)") && e.contains("big"), "{e}");
        std::fs::remove_file(p).unwrap();
    }
}
