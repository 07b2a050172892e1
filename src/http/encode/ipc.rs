//! One Arrow IPC record batch written straight into the answer's buffer: the message (a
//! flatbuffer made with `arrow-ipc`'s own generated builders, the calls in the order its
//! writer makes them) and the body, each column's bytes copied in once. The bytes are those
//! of `arrow_ipc::writer::StreamWriter` for the same columns (the tests of [`super::arrow`]
//! hold them equal), without building arrays first.
//!
//! The layout is the IPC format's (<https://arrow.apache.org/docs/format/Columnar.html>):
//! a message is the continuation marker `0xFFFFFFFF`, the length of the flatbuffer padded so
//! that the body starts on a multiple of 64 bytes, the flatbuffer, its padding; then the
//! body, each buffer padded to 64 bytes. A column without nulls has an empty validity
//! buffer; an f64 column then has its values, a utf8 column its `i32` offsets and its bytes.

use arrow_buffer::ToByteSlice;
use arrow_ipc::writer::{write_message, DictionaryTracker, IpcDataGenerator, IpcWriteOptions};
use arrow_schema::{ArrowError, Schema};
use flatbuffers::FlatBufferBuilder;

/// The buffers' alignment in the body (arrow's default write options).
const ALIGNMENT: usize = 64;
/// The IPC continuation marker that starts each message (format v0.15 and later).
const CONTINUATION: [u8; 4] = [0xff; 4];

/// The bytes that pad `len` to the alignment.
fn padding(len: usize) -> usize {
    len.next_multiple_of(ALIGNMENT) - len
}

/// The stream's first message, its schema, as `StreamWriter` starts a stream with it.
///
/// # Errors
/// Arrow's, if it cannot write the schema (it can: no dictionaries here).
pub fn schema_message(schema: &Schema) -> Result<Vec<u8>, ArrowError> {
    let options = IpcWriteOptions::default();
    let encoded = IpcDataGenerator::default().schema_to_bytes_with_dictionary_tracker(
        schema,
        &mut DictionaryTracker::new(false),
        &options,
    );
    let mut head = Vec::new();
    write_message(&mut head, encoded, &options)?;
    Ok(head)
}

/// The shape of one column of a batch without nulls.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    /// f64 values, one per row.
    Float64,
    /// utf8 strings, one per row, of this many bytes in all.
    Utf8 {
        /// The bytes of all the strings.
        bytes: usize,
    },
}

/// The record batch of `rows` rows and columns shaped as `shapes`, written column by column
/// into a buffer sized for it at once.
pub struct BatchWriter {
    out: Vec<u8>,
    rows: usize,
}

impl BatchWriter {
    /// Starts the batch after `head` (the stream's schema message): writes the batch's
    /// message and leaves room for the body and the end-of-stream marker.
    pub fn new(head: Vec<u8>, rows: usize, shapes: &[Shape]) -> Self {
        let mut nodes = Vec::with_capacity(shapes.len());
        let mut buffers = Vec::with_capacity(3 * shapes.len());
        let mut offset = 0usize;
        let mut buffer = |len: usize| {
            buffers.push(arrow_ipc::Buffer::new(offset as i64, len as i64));
            offset += len + padding(len);
        };
        for shape in shapes {
            nodes.push(arrow_ipc::FieldNode::new(rows as i64, 0));
            buffer(0); // no nulls: an empty validity bitmap
            match shape {
                Shape::Float64 => buffer(8 * rows),
                Shape::Utf8 { bytes } => {
                    buffer(4 * (rows + 1));
                    buffer(*bytes);
                }
            }
        }
        let body_len = offset;
        let mut fbb = FlatBufferBuilder::new();
        let buffers = fbb.create_vector(&buffers);
        let nodes = fbb.create_vector(&nodes);
        let mut batch = arrow_ipc::RecordBatchBuilder::new(&mut fbb);
        batch.add_length(rows as i64);
        batch.add_nodes(nodes);
        batch.add_buffers(buffers);
        let batch = batch.finish();
        let mut message = arrow_ipc::MessageBuilder::new(&mut fbb);
        message.add_version(arrow_ipc::MetadataVersion::V5);
        message.add_header_type(arrow_ipc::MessageHeader::RecordBatch);
        message.add_bodyLength(body_len as i64);
        message.add_header(batch.as_union_value());
        let root = message.finish();
        fbb.finish(root, None);
        let meta = fbb.finished_data();
        // The marker and the length (8 bytes), the flatbuffer and its padding: a multiple of 64.
        let padded = (meta.len() + 8).next_multiple_of(ALIGNMENT) - 8;

        let mut out = head;
        out.reserve_exact(8 + padded + body_len + 8);
        out.extend_from_slice(&CONTINUATION);
        out.extend_from_slice(&(padded as i32).to_le_bytes());
        out.extend_from_slice(meta);
        out.resize(out.len() + padded - meta.len(), 0);
        Self { out, rows }
    }

    /// The next column, f64: one value per row, in order (copied as they lie in memory, the
    /// native byte order, as arrow writes its buffers).
    pub fn float64(&mut self, values: &[f64]) {
        debug_assert_eq!(values.len(), self.rows, "a column of another length");
        self.out.extend_from_slice(values.to_byte_slice());
        self.pad(8 * self.rows);
    }

    /// The next column, utf8: one string per row (of the total length given in its shape,
    /// which the caller keeps within `i32`, as the format's offsets are).
    pub fn utf8<'a>(&mut self, values: impl Iterator<Item = &'a str> + Clone) {
        // Native order, as arrow writes an offsets buffer (and the values, [`Self::float64`]).
        let mut end = 0i32;
        self.out.extend_from_slice(&end.to_ne_bytes());
        for v in values.clone() {
            end += v.len() as i32;
            self.out.extend_from_slice(&end.to_ne_bytes());
        }
        self.pad(4 * (self.rows + 1));
        for v in values {
            self.out.extend_from_slice(v.as_bytes());
        }
        self.pad(end as usize);
    }

    /// Zeros to pad a buffer of `len` bytes.
    fn pad(&mut self, len: usize) {
        self.out.resize(self.out.len() + padding(len), 0);
    }

    /// The stream: the batch, then the end-of-stream marker.
    pub fn finish(mut self) -> Vec<u8> {
        self.out.extend_from_slice(&CONTINUATION);
        self.out.extend_from_slice(&0i32.to_le_bytes());
        self.out
    }
}
