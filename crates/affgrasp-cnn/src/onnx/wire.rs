//! A protobuf wire-format reader: just enough to walk the fields of a message.
//!
//! Encoding (protobuf language guide, "Encoding"): a message is a sequence of fields, each a
//! varint key `field_number << 3 | wire_type` followed by a value: 0 = varint, 1 = 8 bytes,
//! 2 = varint length + bytes (strings, sub-messages, packed repeated scalars), 5 = 4 bytes.
//! Wire types 3 and 4 (groups) are not used by ONNX and are rejected.

use crate::CnnError;

/// One field value, undecoded beyond its wire type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Value<'a> {
    Varint(u64),
    Fixed64(u64),
    Bytes(&'a [u8]),
    Fixed32(u32),
}

/// Iterates over the fields of one message.
#[derive(Debug, Clone)]
pub(crate) struct Fields<'a> {
    buf: &'a [u8],
    pos: usize,
}

fn truncated(what: &str) -> CnnError {
    CnnError::OnnxWire(format!("file ends inside a {what} (truncated?)"))
}

fn read_varint(buf: &[u8], pos: &mut usize) -> Result<u64, CnnError> {
    let mut value = 0u64;
    for shift in (0..64).step_by(7) {
        let byte = *buf.get(*pos).ok_or_else(|| truncated("varint"))?;
        *pos += 1;
        value |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return Ok(value);
        }
    }
    Err(CnnError::OnnxWire("varint longer than 10 bytes".into()))
}

fn take<'a>(buf: &'a [u8], pos: &mut usize, len: usize, what: &str) -> Result<&'a [u8], CnnError> {
    let end = pos.checked_add(len).filter(|&e| e <= buf.len()).ok_or_else(|| truncated(what))?;
    let bytes = &buf[*pos..end];
    *pos = end;
    Ok(bytes)
}

impl<'a> Fields<'a> {
    pub(crate) fn new(buf: &'a [u8]) -> Self {
        Fields { buf, pos: 0 }
    }

    /// The next `(field number, value)`, or `None` at the end of the message.
    pub(crate) fn next_field(&mut self) -> Result<Option<(u32, Value<'a>)>, CnnError> {
        if self.pos == self.buf.len() {
            return Ok(None);
        }
        let key = read_varint(self.buf, &mut self.pos)?;
        let field = u32::try_from(key >> 3).map_err(|_| CnnError::OnnxWire(format!("field number {} too large", key >> 3)))?;
        let value = match key & 7 {
            0 => Value::Varint(read_varint(self.buf, &mut self.pos)?),
            1 => {
                let b = take(self.buf, &mut self.pos, 8, "fixed64")?;
                Value::Fixed64(u64::from_le_bytes(b.try_into().expect("8 bytes")))
            }
            2 => {
                let len = read_varint(self.buf, &mut self.pos)?;
                let len = usize::try_from(len).map_err(|_| truncated("length-delimited field"))?;
                Value::Bytes(take(self.buf, &mut self.pos, len, "length-delimited field")?)
            }
            5 => {
                let b = take(self.buf, &mut self.pos, 4, "fixed32")?;
                Value::Fixed32(u32::from_le_bytes(b.try_into().expect("4 bytes")))
            }
            other => return Err(CnnError::OnnxWire(format!("field {field} has unsupported wire type {other}"))),
        };
        Ok(Some((field, value)))
    }
}

impl<'a> Value<'a> {
    pub(crate) fn bytes(self, what: &str) -> Result<&'a [u8], CnnError> {
        match self {
            Value::Bytes(b) => Ok(b),
            _ => Err(CnnError::OnnxWire(format!("{what} is not length-delimited"))),
        }
    }

    pub(crate) fn string(self, what: &str) -> Result<String, CnnError> {
        String::from_utf8(self.bytes(what)?.to_vec()).map_err(|_| CnnError::OnnxWire(format!("{what} is not UTF-8")))
    }

    /// A varint read as a two's-complement int64 (protobuf `int64`/`int32`).
    pub(crate) fn int(self, what: &str) -> Result<i64, CnnError> {
        match self {
            Value::Varint(v) => Ok(v as i64),
            _ => Err(CnnError::OnnxWire(format!("{what} is not a varint"))),
        }
    }

    pub(crate) fn float(self, what: &str) -> Result<f32, CnnError> {
        match self {
            Value::Fixed32(v) => Ok(f32::from_bits(v)),
            _ => Err(CnnError::OnnxWire(format!("{what} is not a 32-bit float"))),
        }
    }

    /// Appends a repeated int64 field's value(s), packed or not.
    pub(crate) fn push_ints(self, out: &mut Vec<i64>, what: &str) -> Result<(), CnnError> {
        match self {
            Value::Bytes(b) => {
                let mut pos = 0;
                while pos < b.len() {
                    out.push(read_varint(b, &mut pos)? as i64);
                }
                Ok(())
            }
            v => {
                out.push(v.int(what)?);
                Ok(())
            }
        }
    }

    /// Appends a repeated float field's value(s), packed or not.
    pub(crate) fn push_floats(self, out: &mut Vec<f32>, what: &str) -> Result<(), CnnError> {
        match self {
            Value::Bytes(b) => {
                if b.len() % 4 != 0 {
                    return Err(CnnError::OnnxWire(format!("packed {what} has {} bytes, not a multiple of 4", b.len())));
                }
                out.extend(b.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])));
                Ok(())
            }
            v => {
                out.push(v.float(what)?);
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_protobuf_guides_150_example() {
        // Field 1, varint 150: 08 96 01.
        let mut f = Fields::new(&[0x08, 0x96, 0x01]);
        assert_eq!(f.next_field().unwrap(), Some((1, Value::Varint(150))));
        assert_eq!(f.next_field().unwrap(), None);
    }

    #[test]
    fn a_length_running_past_the_end_is_a_truncation_error() {
        let mut f = Fields::new(&[0x12, 0x05, b'a', b'b']);
        let err = f.next_field().unwrap_err();
        assert!(err.to_string().contains("truncated"), "{err}");
    }

    #[test]
    fn packed_and_unpacked_ints_read_the_same() {
        let mut packed = Vec::new();
        Value::Bytes(&[0x03, 0x8e, 0x02]).push_ints(&mut packed, "ints").unwrap();
        let mut single = Vec::new();
        Value::Varint(3).push_ints(&mut single, "ints").unwrap();
        Value::Varint(270).push_ints(&mut single, "ints").unwrap();
        assert_eq!(packed, vec![3, 270]);
        assert_eq!(packed, single);
    }

    #[test]
    fn negative_int64_is_ten_bytes_of_twos_complement() {
        let minus_one = [0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01];
        let mut pos = 0;
        assert_eq!(read_varint(&minus_one, &mut pos).unwrap() as i64, -1);
    }
}
