//! Plain CDR (XCDR1, little endian) with the 4-byte RTPS encapsulation header, exactly as a ROS 2
//! sample's serialized payload looks (and as rosbag2/MCAP store each message).
//!
//! RustDDS serialises with `cdr-encoding` through ros2-client's publisher; this module uses the
//! same crate and version, so golden bytes checked here are the bytes the nodes send.

use byteorder::LittleEndian;
use serde::{de::DeserializeOwned, Serialize};

/// Encapsulation header of a little-endian plain CDR payload: representation id CDR_LE
/// (0x0001, big-endian on the wire) and two zero option bytes.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    #[error("CDR encoding failed: {0}")]
    Encode(String),
    #[error("CDR decoding failed: {0}")]
    Decode(String),
    #[error("unsupported encapsulation {0:02x?} (want CDR_LE 00 01)")]
    Encapsulation([u8; 2]),
    #[error("payload shorter than the 4-byte encapsulation header")]
    Short,
}

/// The CDR body (no header) of `msg`.
pub fn to_body<T: Serialize>(msg: &T) -> Result<Vec<u8>, CdrError> {
    cdr_encoding::to_vec::<T, LittleEndian>(msg).map_err(|e| CdrError::Encode(e.to_string()))
}

/// Header + body: the serialized payload of a DDS sample, the data of an MCAP `cdr` message.
pub fn encode<T: Serialize>(msg: &T) -> Result<Vec<u8>, CdrError> {
    let mut v = CDR_LE_HEADER.to_vec();
    v.extend(to_body(msg)?);
    Ok(v)
}

/// Decodes a payload with header. Up to 3 zero bytes of trailing padding (writers may pad the
/// payload to a multiple of 4) are accepted; anything else left over is an error, because it
/// means the type does not match what was sent.
pub fn decode<T: DeserializeOwned>(payload: &[u8]) -> Result<T, CdrError> {
    if payload.len() < 4 {
        return Err(CdrError::Short);
    }
    if payload[0..2] != CDR_LE_HEADER[0..2] {
        return Err(CdrError::Encapsulation([payload[0], payload[1]]));
    }
    let body = &payload[4..];
    let (v, used) = cdr_encoding::from_bytes::<T, LittleEndian>(body).map_err(|e| CdrError::Decode(e.to_string()))?;
    let rest = &body[used..];
    if rest.len() > 3 || rest.iter().any(|b| *b != 0) {
        return Err(CdrError::Decode(format!("{} bytes left over after the message", rest.len())));
    }
    Ok(v)
}
