//! `<name>.nodes.parquet` and `<name>.joints.parquet`: the columns of the
//! CSV files with their types (float64, the segment and joint indices as
//! int64, kinds as dictionary-encoded strings, undefined values as nulls),
//! each column's unit and meaning in the file's key-value metadata.
//!
//! Written with the Apache Parquet crate's column writers, one row group of
//! [`ROW_GROUP_NODES`] nodes at a time, so memory does not grow with the node
//! count; the values are those of the CSV ([`crate::columns::as_written`]).
//!
//! Two checksums guard the values (a flipped bit of a double is a different
//! number, which no decoder notices):
//! - every page header carries Parquet's `crc` field, the CRC-32 of the
//!   page's compressed bytes, which pyarrow (`page_checksum_verification=True`),
//!   Arrow's and Spark's readers verify; the Parquet crate (60) does not write
//!   it, so `CrcPageWriter` splices it into each header;
//! - the key-value entry [`CHECKSUMS_KEY`] holds, per row group, its row count
//!   and for each column chunk its place in the file, its value count and the
//!   CRC-32 of all its bytes, page headers included (page CRCs do not cover
//!   the headers, whose encoding and value count decide what the bytes mean).
//!
//! [`verify`] checks the entry against the footer and the bytes; `export` and
//! `inspect` refuse a file that fails it.

use crate::columns::{
    ColumnType, JointColumn, JointRow, NodeColumns, SegmentKind, NODE_COLUMNS, Q,
};
use crate::error::{Error, InputError};
use crate::format::csv::{joint_columns, JointValues, WriteStats};
use crate::mesh::Mesh;
use bytes::Bytes;
use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as Physical, ZstdLevel};
use parquet::column::page::{CompressedPage, PageWriteSpec, PageWriter};
use parquet::column::writer::{
    get_column_writer, get_typed_column_writer_mut, ColumnCloseResult, ColumnWriter,
    ColumnWriterImpl,
};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::metadata::{KeyValue, RowGroupMetaData};
use parquet::file::properties::WriterPropertiesPtr;
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::{SerializedFileWriter, SerializedPageWriter, TrackedWrite};
use parquet::schema::types::{ColumnDescPtr, ColumnPath, Type};
use rayon::prelude::*;
use std::fs::File;
use std::io::{self, Write};
use std::path::Path;
use std::sync::Arc;

/// Nodes per row group: 32 chunks of the mesh, about 27 MB of values.
pub const ROW_GROUP_NODES: usize = 32 * crate::mesh::CHUNK_NODES;

fn io_error(e: ParquetError) -> io::Error {
    match e {
        ParquetError::External(e) => match e.downcast::<io::Error>() {
            Ok(e) => *e,
            Err(e) => io::Error::other(e),
        },
        e => io::Error::other(e),
    }
}

/// A column of the schema.
fn field(name: &str, physical: Physical, optional: bool, text: bool) -> Arc<Type> {
    let repetition = match optional {
        true => Repetition::OPTIONAL,
        false => Repetition::REQUIRED,
    };
    let mut b = Type::primitive_type_builder(name, physical).with_repetition(repetition);
    if text {
        b = b.with_logical_type(Some(LogicalType::String));
    }
    Arc::new(b.build().expect("a valid column type"))
}

fn schema(name: &str, fields: Vec<Arc<Type>>) -> Arc<Type> {
    Arc::new(
        Type::group_type_builder(name)
            .with_fields(fields)
            .build()
            .expect("a valid schema"),
    )
}

/// A file writer of table `name` with these columns: zstd level 3 (polars'
/// default), a dictionary for every word column and none for the doubles (a
/// dictionary of distinct floats costs time and, measured on a 1 M-node line,
/// made the file 28 % larger), the doubles byte-stream split (each byte in its
/// own stream, so zstd sees the slowly varying high bytes together: half the
/// size of plain).
fn file_writer<'w>(
    out: &'w mut (dyn Write + Send),
    name: &str,
    fields: Vec<Arc<Type>>,
    metadata: Vec<KeyValue>,
) -> io::Result<SerializedFileWriter<&'w mut (dyn Write + Send)>> {
    let mut b = WriterProperties::builder()
        .set_writer_version(WriterVersion::PARQUET_1_0)
        .set_dictionary_enabled(false)
        .set_compression(Compression::ZSTD(
            ZstdLevel::try_new(3).expect("3 is a zstd level"),
        ))
        .set_created_by(format!("trackprep {}", env!("CARGO_PKG_VERSION")))
        .set_max_row_group_row_count(Some(ROW_GROUP_NODES))
        .set_key_value_metadata(Some(metadata));
    for f in &fields {
        let path = ColumnPath::from(f.name());
        b = match f.get_physical_type() {
            Physical::DOUBLE => b.set_column_encoding(path, Encoding::BYTE_STREAM_SPLIT),
            Physical::BYTE_ARRAY => b.set_column_dictionary_enabled(path, true),
            _ => b,
        };
    }
    SerializedFileWriter::new(out, schema(name, fields), Arc::new(b.build())).map_err(io_error)
}

/// The key-value entry holding the row counts and column chunk checksums
/// (format in [`checksum_entry`]).
pub const CHECKSUMS_KEY: &str = "trackprep.checksums";

/// A page writer that writes each page as the crate's [`SerializedPageWriter`]
/// does, into `out`, with the page header's `crc` field set.
struct CrcPageWriter<'a> {
    out: &'a mut Vec<u8>,
    /// The page as the crate's writer serializes it, reused from page to page.
    scratch: Vec<u8>,
}

impl PageWriter for CrcPageWriter<'_> {
    fn write_page(&mut self, page: CompressedPage) -> Result<PageWriteSpec, ParquetError> {
        let data_len = page.compressed_size();
        self.scratch.clear();
        let mut scratch = TrackedWrite::new(&mut self.scratch);
        let mut spec = SerializedPageWriter::new(&mut scratch).write_page(page)?;
        scratch.into_inner()?;
        let header_len = self.scratch.len() - data_len;
        let (header, data) = self.scratch.split_at(header_len);
        let header = with_crc(header, crc32fast::hash(data))?;
        let added = header.len() - header_len;
        spec.offset = self.out.len() as u64;
        spec.compressed_size += added;
        spec.uncompressed_size += added;
        spec.bytes_written += added as u64;
        self.out.extend_from_slice(&header);
        self.out.extend_from_slice(data);
        Ok(spec)
    }

    fn close(&mut self) -> Result<(), ParquetError> {
        Ok(())
    }
}

/// A page header in Thrift's compact encoding, as the Parquet crate writes
/// it, with field 4 (`crc`, i32) inserted: the crate writes fields 1 to 3
/// (page type and sizes, i32 each) and then field 5, 7 or 8 (the page type's
/// header, a struct) and nothing between. Any other layout is an error, so a
/// change of the crate's writer fails the tests instead of writing a bad
/// header.
fn with_crc(header: &[u8], crc: u32) -> Result<Vec<u8>, ParquetError> {
    let unexpected = || {
        ParquetError::General(
            "a page header whose layout trackprep does not know: cannot add its checksum".into(),
        )
    };
    // A short field header: the field id's difference from the previous
    // one (high nibble) and the compact type (low nibble; 5 is i32).
    const I32_NEXT_FIELD: u8 = 0x15;
    let mut at = 0;
    for _ in 0..3 {
        if header.get(at) != Some(&I32_NEXT_FIELD) {
            return Err(unexpected());
        }
        at += 1;
        // A varint: bytes with the high bit set, then one without.
        while header.get(at).ok_or_else(unexpected)? & 0x80 != 0 {
            at += 1;
        }
        at += 1;
    }
    let next = *header.get(at).ok_or_else(unexpected)?;
    if next >> 4 < 2 || next & 0x0f != 12 {
        return Err(unexpected());
    }
    let mut out = Vec::with_capacity(header.len() + 6);
    out.extend_from_slice(&header[..at]);
    out.push(I32_NEXT_FIELD);
    let crc = crc as i32;
    let mut zigzag = ((crc << 1) ^ (crc >> 31)) as u32;
    while zigzag >= 0x80 {
        out.push(zigzag as u8 | 0x80);
        zigzag >>= 7;
    }
    out.push(zigzag as u8);
    // The next field now follows field 4: one less to add.
    out.push(next - 0x10);
    out.extend_from_slice(&header[at + 1..]);
    Ok(out)
}

/// A column chunk encoded and compressed into memory.
struct EncodedColumn {
    bytes: Bytes,
    close: ColumnCloseResult,
    /// CRC-32 of `bytes`.
    crc: u32,
}

/// One column chunk encoded and compressed into memory by `write`, its pages
/// with CRCs, for
/// [`parquet::file::writer::SerializedRowGroupWriter::append_column`].
fn encode_column(
    descr: ColumnDescPtr,
    props: &WriterPropertiesPtr,
    write: impl FnOnce(&mut ColumnWriter<'_>) -> Result<(), ParquetError>,
) -> Result<EncodedColumn, ParquetError> {
    let mut out = Vec::new();
    let mut col = get_column_writer(
        descr,
        props.clone(),
        Box::new(CrcPageWriter {
            out: &mut out,
            scratch: Vec::new(),
        }),
    );
    write(&mut col)?;
    let close = col.close()?;
    Ok(EncodedColumn {
        crc: crc32fast::hash(&out),
        bytes: Bytes::from(out),
        close,
    })
}

/// Appends the encoded columns of a row group to `writer`; returns their CRCs.
fn append_row_group(
    writer: &mut SerializedFileWriter<&mut (dyn Write + Send)>,
    columns: Vec<Result<EncodedColumn, ParquetError>>,
) -> io::Result<Vec<u32>> {
    let mut rg = writer.next_row_group().map_err(io_error)?;
    let mut crcs = Vec::with_capacity(columns.len());
    for column in columns {
        let column = column.map_err(io_error)?;
        crcs.push(column.crc);
        rg.append_column(&column.bytes, column.close)
            .map_err(io_error)?;
    }
    rg.close().map_err(io_error)?;
    Ok(crcs)
}

/// The first byte of a column chunk and its length, from the footer; `None`
/// where these are negative (a damaged footer).
fn chunk_range(column: &parquet::file::metadata::ColumnChunkMetaData) -> Option<(u64, u64)> {
    let start = column
        .dictionary_page_offset()
        .unwrap_or_else(|| column.data_page_offset());
    Some((
        u64::try_from(start).ok()?,
        u64::try_from(column.compressed_size()).ok()?,
    ))
}

/// The [`CHECKSUMS_KEY`] entry of the row groups written: a line per row
/// group, its row count and then, for each column chunk, `start,length,
/// values,crc` (its first byte in the file, its length, its value count,
/// the CRC-32 of its bytes in lowercase hex), separated by spaces.
fn checksum_entry(row_groups: &[RowGroupMetaData], crcs: &[Vec<u32>]) -> KeyValue {
    let mut text = String::new();
    for (group, crcs) in row_groups.iter().zip(crcs) {
        text.push_str(&group.num_rows().to_string());
        for (column, crc) in group.columns().iter().zip(crcs) {
            let (start, length) = chunk_range(column).unwrap_or_default();
            text.push_str(&format!(
                " {start},{length},{},{crc:08x}",
                column.num_values()
            ));
        }
        text.push('\n');
    }
    KeyValue::new(CHECKSUMS_KEY.to_string(), text)
}

/// Whether a schema column may hold nulls.
fn is_optional(field: &Type) -> bool {
    field.get_basic_info().repetition() == Repetition::OPTIONAL
}

/// Writes the checksums entry and the footer; returns the size of the whole
/// file. `crcs` are those of the row groups' column chunks.
fn finish(
    mut writer: SerializedFileWriter<&mut (dyn Write + Send)>,
    crcs: &[Vec<u32>],
) -> io::Result<u64> {
    let entry = checksum_entry(writer.flushed_row_groups(), crcs);
    writer.append_key_value_metadata(entry);
    writer.finish().map_err(io_error)?;
    Ok(writer.bytes_written() as u64)
}

/// The key-value metadata of the node file: `<column>.unit` and
/// `<column>.description` for every column, and what wrote it.
fn node_metadata() -> Vec<KeyValue> {
    let mut kv = vec![KeyValue::new(
        "trackprep.file".to_string(),
        Table::Nodes.name().to_string(),
    )];
    for c in &NODE_COLUMNS {
        kv.push(KeyValue::new(
            format!("{}.unit", c.name),
            c.unit.to_string(),
        ));
        kv.push(KeyValue::new(
            format!("{}.description", c.name),
            c.description.to_string(),
        ));
    }
    kv
}

/// Writes doubles, as nulls where NaN when `optional`.
fn write_doubles(
    w: &mut ColumnWriterImpl<'_, DoubleType>,
    values: &[f64],
    optional: bool,
) -> Result<(), ParquetError> {
    if !optional {
        w.write_batch(values, None, None)?;
        return Ok(());
    }
    let (mut defined, mut levels) = (Vec::new(), Vec::with_capacity(values.len()));
    for &v in values {
        levels.push(i16::from(!v.is_nan()));
        if !v.is_nan() {
            defined.push(v);
        }
    }
    w.write_batch(&defined, Some(&levels), None)?;
    Ok(())
}

/// The node file's columns.
fn node_fields() -> Vec<Arc<Type>> {
    NODE_COLUMNS
        .iter()
        .map(|c| match c.kind {
            ColumnType::Number => field(c.name, Physical::DOUBLE, false, false),
            ColumnType::Optional => field(c.name, Physical::DOUBLE, true, false),
            ColumnType::Segment => field(c.name, Physical::INT64, false, false),
            ColumnType::Kind => field(c.name, Physical::BYTE_ARRAY, false, true),
        })
        .collect()
}

/// The joints report's columns.
fn joint_fields() -> Vec<Arc<Type>> {
    JointColumn::all()
        .map(|c| {
            let name = c.name();
            match c {
                JointColumn::Joint => field(&name, Physical::INT64, false, false),
                JointColumn::S => field(&name, Physical::DOUBLE, false, false),
                JointColumn::LeftKind | JointColumn::RightKind => {
                    field(&name, Physical::BYTE_ARRAY, false, true)
                }
                JointColumn::Changed => field(&name, Physical::BYTE_ARRAY, true, true),
                JointColumn::Value(..)
                | JointColumn::Station
                | JointColumn::ClosurePosition
                | JointColumn::ClosureDirection => field(&name, Physical::DOUBLE, true, false),
            }
        })
        .collect()
}

/// Writes the node file of `mesh` to `out`, a row group at a time (its
/// chunks computed in parallel, then its columns encoded and compressed in
/// parallel); `progress` gets the rows written so far.
pub fn write_nodes(
    mesh: &Mesh<'_>,
    out: &mut (dyn Write + Send),
    progress: &(dyn Fn(u64) + Sync),
) -> io::Result<WriteStats> {
    let mut writer = file_writer(out, Table::Nodes.name(), node_fields(), node_metadata())?;
    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    let per_group = ROW_GROUP_NODES / crate::mesh::CHUNK_NODES;
    let kinds: Vec<ByteArray> = SegmentKind::ALL
        .iter()
        .map(|k| ByteArray::from(k.name()))
        .collect();
    let (mut rows, mut crcs) = (0, Vec::new());
    for group in ranges.chunks(per_group.max(1)) {
        let columns = NodeColumns::of_chunks(mesh, group);
        // The columns are encoded and compressed side by side, each into
        // memory, then appended to the row group in schema order.
        let (schema, props) = (writer.schema_descr(), writer.properties());
        let encoded: Vec<_> = (0..NODE_COLUMNS.len())
            .into_par_iter()
            .map(|i| {
                encode_column(schema.column(i), props, |col| match NODE_COLUMNS[i].kind {
                    kind @ (ColumnType::Number | ColumnType::Optional) => write_doubles(
                        get_typed_column_writer_mut(col),
                        &columns.values[i],
                        kind == ColumnType::Optional,
                    ),
                    ColumnType::Segment => {
                        let v: Vec<i64> = columns.segment.iter().map(|&s| s as i64).collect();
                        get_typed_column_writer_mut::<Int64Type>(col)
                            .write_batch(&v, None, None)
                            .map(|_| ())
                    }
                    ColumnType::Kind => {
                        let v: Vec<ByteArray> = columns
                            .kind
                            .iter()
                            .map(|k| kinds[usize::from(k.code())].clone())
                            .collect();
                        get_typed_column_writer_mut::<ByteArrayType>(col)
                            .write_batch(&v, None, None)
                            .map(|_| ())
                    }
                })
            })
            .collect();
        crcs.push(append_row_group(&mut writer, encoded)?);
        rows += columns.len();
        progress(rows as u64);
    }
    Ok(WriteStats {
        rows,
        bytes: finish(writer, &crcs)?,
    })
}

/// Writes the joints report to `out` as one row group.
pub fn write_joints(joints: &[JointRow], out: &mut (dyn Write + Send)) -> io::Result<WriteStats> {
    write_joint_rows(joints.iter().copied(), out)
}

/// Joints fed to the column writers at a time: a multiple of the writers'
/// batch of 1024 values, so that their pages and statistics are those of
/// one call with every value.
const JOINT_BATCH: usize = 4096;

/// [`write_joints`] from the rows as they come: every column's writer is
/// open at once and fed [`JOINT_BATCH`] joints at a time, so memory holds
/// the columns' compressed pages (the row group's bytes), not the rows.
pub fn write_joint_rows(
    joints: impl Iterator<Item = JointRow>,
    out: &mut (dyn Write + Send),
) -> io::Result<WriteStats> {
    let fields = joint_fields();
    let mut metadata = vec![KeyValue::new(
        "trackprep.file".to_string(),
        Table::Joints.name().to_string(),
    )];
    for c in [
        JointColumn::S,
        JointColumn::Station,
        JointColumn::ClosurePosition,
        JointColumn::ClosureDirection,
    ] {
        metadata.push(KeyValue::new(
            format!("{}.unit", c.name()),
            c.unit().symbol().to_string(),
        ));
    }
    for q in Q::ALL {
        metadata.push(KeyValue::new(
            format!("{}.unit", q.name()),
            q.unit().report_symbol().to_string(),
        ));
        metadata.push(KeyValue::new(
            format!("{}.description", q.name()),
            format!(
                "{}: columns {n}_left, {n}_right, {n}_jump",
                q.description(),
                n = q.name()
            ),
        ));
    }
    let mut writer = file_writer(out, Table::Joints.name(), fields.clone(), metadata)?;
    let mut outs: Vec<Vec<u8>> = vec![Vec::new(); fields.len()];
    let mut columns = open_columns(&writer, &mut outs);
    let optional: Vec<bool> = fields.iter().map(|f| is_optional(f)).collect();
    let (mut rows, mut batch) = (0, Vec::with_capacity(JOINT_BATCH));
    let mut joints = joints.peekable();
    while joints.peek().is_some() {
        batch.clear();
        batch.extend(joints.by_ref().take(JOINT_BATCH));
        rows += batch.len();
        for ((col, (_, values)), &optional) in
            columns.iter_mut().zip(joint_columns(&batch)).zip(&optional)
        {
            write_joint_values(col, &values, optional).map_err(io_error)?;
        }
    }
    let encoded = encoded_columns(close_columns(columns)?, outs);
    let crcs = vec![append_row_group(&mut writer, encoded)?];
    Ok(WriteStats {
        rows,
        bytes: finish(writer, &crcs)?,
    })
}

/// A writer for each of `writer`'s columns, all open at once, each writing
/// its pages into its own `outs` entry: a row group fed batch by batch
/// (batches of a multiple of 1024 rows give the pages of one call).
fn open_columns<'a>(
    writer: &SerializedFileWriter<&mut (dyn Write + Send)>,
    outs: &'a mut [Vec<u8>],
) -> Vec<ColumnWriter<'a>> {
    let (schema, props) = (writer.schema_descr(), writer.properties());
    outs.iter_mut()
        .enumerate()
        .map(|(i, out)| {
            get_column_writer(
                schema.column(i),
                props.clone(),
                Box::new(CrcPageWriter {
                    out,
                    scratch: Vec::new(),
                }),
            )
        })
        .collect()
}

/// Closes the writers of [`open_columns`].
fn close_columns(columns: Vec<ColumnWriter<'_>>) -> io::Result<Vec<ColumnCloseResult>> {
    columns
        .into_iter()
        .map(|col| col.close().map_err(io_error))
        .collect()
}

/// The closed columns with their bytes, for [`append_row_group`].
fn encoded_columns(
    closed: Vec<ColumnCloseResult>,
    outs: Vec<Vec<u8>>,
) -> Vec<Result<EncodedColumn, ParquetError>> {
    closed
        .into_iter()
        .zip(outs)
        .map(|(close, out)| {
            Ok(EncodedColumn {
                crc: crc32fast::hash(&out),
                bytes: Bytes::from(out),
                close,
            })
        })
        .collect()
}

/// Writes one joints column's values to its column writer.
fn write_joint_values(
    col: &mut ColumnWriter<'_>,
    values: &JointValues,
    optional: bool,
) -> Result<(), ParquetError> {
    match values {
        JointValues::Index(v) => {
            let v: Vec<i64> = v.iter().map(|&i| i as i64).collect();
            get_typed_column_writer_mut::<Int64Type>(col)
                .write_batch(&v, None, None)
                .map(|_| ())
        }
        JointValues::Number(v) => write_doubles(get_typed_column_writer_mut(col), v, optional),
        JointValues::Text(v) => {
            let present: Vec<ByteArray> = v
                .iter()
                .flatten()
                .map(|t| ByteArray::from(t.as_str()))
                .collect();
            let levels: Vec<i16> = v.iter().map(|t| i16::from(t.is_some())).collect();
            get_typed_column_writer_mut::<ByteArrayType>(col)
                .write_batch(&present, optional.then_some(&levels[..]), None)
                .map(|_| ())
        }
    }
}

/// The tables trackprep writes as Parquet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table {
    /// `<name>.nodes.parquet`.
    Nodes,
    /// `<name>.joints.parquet`.
    Joints,
    /// `<name>.rails.parquet` (SPEC section 7).
    Rails,
    /// `<name>.rail_joints.parquet`.
    RailJoints,
}

impl Table {
    /// Every table.
    pub const ALL: [Table; 4] = [Table::Nodes, Table::Joints, Table::Rails, Table::RailJoints];
}

/// The rails file's columns: every one a float64.
fn rail_fields() -> Vec<Arc<Type>> {
    crate::columns::rails::RAIL_COLUMNS
        .iter()
        .map(|c| field(c.name, Physical::DOUBLE, false, false))
        .collect()
}

/// The rail joints file's columns: `joint` an int64, the others float64.
fn rail_joint_fields() -> Vec<Arc<Type>> {
    std::iter::once(field("joint", Physical::INT64, false, false))
        .chain(
            crate::columns::rails::RAIL_JOINT_COLUMNS
                .iter()
                .map(|c| field(c.name, Physical::DOUBLE, false, false)),
        )
        .collect()
}

/// The key-value metadata of a rails table: what it is, and each column's unit and meaning.
fn rail_metadata(table: Table, columns: Vec<crate::columns::ColumnInfo>) -> Vec<KeyValue> {
    let mut kv = vec![KeyValue::new(
        "trackprep.file".to_string(),
        table.name().to_string(),
    )];
    for c in columns {
        kv.push(KeyValue::new(
            format!("{}.unit", c.name),
            c.unit.to_string(),
        ));
        kv.push(KeyValue::new(
            format!("{}.description", c.name),
            c.description,
        ));
    }
    kv
}

/// Writes `<name>.rails.parquet` of `mesh`: the values of rails.csv (the
/// rails as `canting` places them), a row group of [`ROW_GROUP_NODES`] rows
/// at a time.
pub fn write_rails(
    mesh: &Mesh<'_>,
    canting: &crate::rails::Canting,
    out: &mut (dyn Write + Send),
) -> io::Result<WriteStats> {
    use crate::columns::rails::{rail_rows_iter, RAIL_COLUMNS};
    let metadata = rail_metadata(Table::Rails, crate::columns::rails::column_info());
    let mut writer = file_writer(out, Table::Rails.name(), rail_fields(), metadata)?;
    let (mut rows, mut crcs) = (0, Vec::new());
    let mut iter = rail_rows_iter(mesh, canting).peekable();
    while iter.peek().is_some() {
        let group: Vec<_> = iter.by_ref().take(ROW_GROUP_NODES).collect();
        let (schema, props) = (writer.schema_descr(), writer.properties());
        let encoded: Vec<_> = (0..RAIL_COLUMNS.len())
            .into_par_iter()
            .map(|i| {
                let values: Vec<f64> = group.iter().map(|r| (RAIL_COLUMNS[i].value)(r)).collect();
                encode_column(schema.column(i), props, |col| {
                    write_doubles(get_typed_column_writer_mut(col), &values, false)
                })
            })
            .collect();
        crcs.push(append_row_group(&mut writer, encoded)?);
        rows += group.len();
    }
    Ok(WriteStats {
        rows,
        bytes: finish(writer, &crcs)?,
    })
}

/// Writes `<name>.rail_joints.parquet`: the values of rail_joints.csv, one row group.
pub fn write_rail_joints(
    track: &crate::geometry::Track,
    canting: &crate::rails::Canting,
    out: &mut (dyn Write + Send),
) -> io::Result<WriteStats> {
    use crate::columns::rails::RAIL_JOINT_COLUMNS;
    let metadata = rail_metadata(
        Table::RailJoints,
        crate::columns::rails::joint_column_info(),
    );
    let mut writer = file_writer(out, Table::RailJoints.name(), rail_joint_fields(), metadata)?;
    let mut outs: Vec<Vec<u8>> = vec![Vec::new(); RAIL_JOINT_COLUMNS.len() + 1];
    let mut columns = open_columns(&writer, &mut outs);
    let (mut rows, mut batch) = (0, Vec::with_capacity(JOINT_BATCH));
    let mut joints = crate::rails::rail_joints(track, canting).peekable();
    while joints.peek().is_some() {
        batch.clear();
        batch.extend(joints.by_ref().take(JOINT_BATCH));
        rows += batch.len();
        let index: Vec<i64> = batch.iter().map(|j| j.index as i64).collect();
        get_typed_column_writer_mut::<Int64Type>(&mut columns[0])
            .write_batch(&index, None, None)
            .map_err(io_error)?;
        for (col, c) in columns[1..].iter_mut().zip(&RAIL_JOINT_COLUMNS) {
            let values: Vec<f64> = batch.iter().map(|j| (c.value)(j)).collect();
            write_doubles(get_typed_column_writer_mut(col), &values, false).map_err(io_error)?;
        }
    }
    let encoded = encoded_columns(close_columns(columns)?, outs);
    let crcs = vec![append_row_group(&mut writer, encoded)?];
    Ok(WriteStats {
        rows,
        bytes: finish(writer, &crcs)?,
    })
}

impl Table {
    /// The table's name: the schema's root, the `trackprep.file` entry and
    /// the word before `.parquet` in the file's name.
    pub fn name(self) -> &'static str {
        match self {
            Table::Nodes => "nodes",
            Table::Joints => "joints",
            Table::Rails => "rails",
            Table::RailJoints => "rail_joints",
        }
    }

    /// The schema trackprep writes for the table.
    fn schema(self) -> Arc<Type> {
        match self {
            Table::Nodes => schema(self.name(), node_fields()),
            Table::Joints => schema(self.name(), joint_fields()),
            Table::Rails => schema(self.name(), rail_fields()),
            Table::RailJoints => schema(self.name(), rail_joint_fields()),
        }
    }

    /// What the table holds, for messages.
    fn description(self) -> &'static str {
        match self {
            Table::Nodes => "a node file",
            Table::Joints => "a joints report",
            Table::Rails => "a rails file",
            Table::RailJoints => "a rail joints report",
        }
    }
}

/// Opens a Parquet file for reading; a file that is not one is refused by name.
pub fn open(path: &Path, file: File) -> Result<SerializedFileReader<File>, Error> {
    SerializedFileReader::new(file).map_err(|e| {
        InputError::new(
            path,
            0,
            0,
            format!(
                "not a readable Parquet file: {e} (the file is damaged, truncated or not Parquet)"
            ),
        )
        .into()
    })
}

/// The column names of a Parquet file, in order.
pub fn column_names(reader: &SerializedFileReader<File>) -> Vec<String> {
    reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect()
}

/// The value of key-value entry `key` of a Parquet file, if it has one.
pub fn entry<'r>(reader: &'r SerializedFileReader<File>, key: &str) -> Option<&'r str> {
    reader
        .metadata()
        .file_metadata()
        .key_value_metadata()?
        .iter()
        .find(|kv| kv.key == key)?
        .value
        .as_deref()
}

/// Which of trackprep's tables a Parquet file holds, told by its schema (the
/// columns' names, types and nullability, exactly as trackprep writes them)
/// and its `trackprep.file` entry, which must agree; not by the file's name.
pub fn table_of(path: &Path, reader: &SerializedFileReader<File>) -> Result<Table, Error> {
    let bad = |m: String| Error::from(InputError::new(path, 0, 0, m));
    let root = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .root_schema_ptr();
    let by_schema = Table::ALL.into_iter().find(|t| t.schema() == root);
    let said = entry(reader, "trackprep.file");
    match (by_schema, said) {
        (Some(table), Some(said)) if said == table.name() => Ok(table),
        // "damaged" comes before the quoted text, which a flipped bit may
        // have given a backtick.
        (Some(table), said) => Err(bad(format!(
            "the file is damaged: its columns are those of {}, but its `trackprep.file` entry says `{}`",
            table.description(),
            said.unwrap_or("(none)")
        ))),
        (None, Some(said)) if Table::ALL.iter().any(|t| t.name() == said) => Err(bad(format!(
            "the file is damaged: its `trackprep.file` entry says {said}, but its columns or their types are not those trackprep writes (`{}`)",
            crate::error::excerpt(&column_names(reader).join(","))
        ))),
        (None, _) => Err(bad(format!(
            "the columns `{}` are not those of a table trackprep writes (nodes, joints, rails, rail joints): expected a file written by `trackprep build --format parquet`",
            crate::error::excerpt(&column_names(reader).join(","))
        ))),
    }
}

/// Opens a Parquet file written by `trackprep build --format parquet` and
/// checks it whole: its table ([`table_of`]) and its checksums
/// ([`verify`]); a file without them is refused too, since its values
/// cannot be verified.
pub fn open_verified(path: &Path) -> Result<(SerializedFileReader<File>, Table, Verified), Error> {
    let mut file = crate::input::file::open_input(path)?;
    let reader = open(path, file.try_clone().map_err(|e| Error::io(path, e))?)?;
    let table = table_of(path, &reader)?;
    match verify(path, &reader, &mut file)? {
        Some(verified) => Ok((reader, table, verified)),
        None => Err(InputError::new(
            path,
            0,
            0,
            format!(
                "has no `{CHECKSUMS_KEY}` entry, so its values cannot be verified: written by an older trackprep or another program, or the file is damaged (in that entry's name); build it again with `trackprep build --format parquet`"
            ),
        )
        .into()),
    }
}

/// What [`verify`] checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verified {
    /// Row groups.
    pub row_groups: usize,
    /// Column chunks, each read whole and its CRC-32 compared.
    pub chunks: usize,
}

/// Bytes read at a time to compute a column chunk's CRC.
const VERIFY_BUFFER: usize = 1 << 20;

/// Checks a Parquet file against its [`CHECKSUMS_KEY`] entry: the row
/// counts and each column chunk's place, value count and CRC-32, reading
/// every chunk's bytes from `file` (the file of `reader`). `Ok(None)` if the
/// file has no such entry (not written by trackprep, or by an older one).
/// Any difference is an error that names the row group and the column and
/// says the file is damaged.
pub fn verify(
    path: &Path,
    reader: &SerializedFileReader<File>,
    file: &mut File,
) -> Result<Option<Verified>, Error> {
    use std::io::{Read, Seek, SeekFrom};
    let Some(text) = entry(reader, CHECKSUMS_KEY) else {
        return Ok(None);
    };
    let damaged = |m: String| {
        Error::from(InputError::new(
            path,
            0,
            0,
            // First: a flipped bit may have put a backtick in the quoted text,
            // which messages cut short.
            format!("the file is damaged: {m}"),
        ))
    };
    let meta = reader.metadata();
    let names = column_names(reader);
    let lines: Vec<&str> = text.lines().collect();
    let groups = meta.num_row_groups();
    if lines.len() != groups {
        return Err(damaged(format!(
            "its footer lists {groups} row groups and its `{CHECKSUMS_KEY}` entry {}",
            lines.len()
        )));
    }
    let file_len = file.metadata().map_err(|e| Error::io(path, e))?.len();
    let mut buffer = vec![0u8; VERIFY_BUFFER];
    let mut total_rows = 0i64;
    for (g, line) in lines.iter().enumerate() {
        let group = meta.row_group(g);
        let at = format!("row group {} of {groups}", g + 1);
        let mut fields = line.split(' ');
        let rows: Option<i64> = fields.next().and_then(|r| r.parse().ok());
        if rows != Some(group.num_rows()) {
            return Err(damaged(format!(
                "{at}: the footer says {} rows and the `{CHECKSUMS_KEY}` entry `{}`",
                group.num_rows(),
                line.split(' ').next().unwrap_or("")
            )));
        }
        total_rows = total_rows.saturating_add(group.num_rows());
        let chunks: Vec<&str> = fields.collect();
        if chunks.len() != group.num_columns() || chunks.len() != names.len() {
            return Err(damaged(format!(
                "{at}: {} column chunks in the footer, {} in the `{CHECKSUMS_KEY}` entry",
                group.num_columns(),
                chunks.len()
            )));
        }
        for (c, (chunk, column)) in chunks.iter().zip(group.columns()).enumerate() {
            let at = format!("{at}, column `{}`", names[c]);
            let stored: Option<(u64, u64, i64, u32)> = (|| {
                let mut parts = chunk.split(',');
                let start = parts.next()?.parse().ok()?;
                let length = parts.next()?.parse().ok()?;
                let values = parts.next()?.parse().ok()?;
                let crc = parts.next()?;
                if crc.len() != 8 || parts.next().is_some() {
                    return None;
                }
                Some((start, length, values, u32::from_str_radix(crc, 16).ok()?))
            })();
            let Some((start, length, values, crc)) = stored else {
                return Err(damaged(format!(
                    "{at}: `{chunk}` in the `{CHECKSUMS_KEY}` entry is not `start,length,values,crc32`"
                )));
            };
            let range = chunk_range(column);
            if range != Some((start, length)) || column.num_values() != values {
                return Err(damaged(format!(
                    "{at}: the footer puts the chunk at {} with {} values, the `{CHECKSUMS_KEY}` entry at bytes {start}+{length} with {values}",
                    range.map_or("negative offsets".to_string(), |(s, l)| format!("bytes {s}+{l}")),
                    column.num_values()
                )));
            }
            if !matches!(column.compression(), Compression::ZSTD(_)) {
                return Err(damaged(format!(
                    "{at}: compressed with {}, where trackprep writes zstd",
                    column.compression()
                )));
            }
            if start.checked_add(length).is_none_or(|end| end > file_len) {
                return Err(damaged(format!(
                    "{at}: bytes {start}+{length} run past the end of the file ({file_len} bytes)"
                )));
            }
            file.seek(SeekFrom::Start(start))
                .map_err(|e| Error::io(path, e))?;
            let mut hasher = crc32fast::Hasher::new();
            let mut left = length;
            while left > 0 {
                let n = left.min(VERIFY_BUFFER as u64) as usize;
                file.read_exact(&mut buffer[..n])
                    .map_err(|e| Error::io(path, e))?;
                hasher.update(&buffer[..n]);
                left -= n as u64;
            }
            let found = hasher.finalize();
            if found != crc {
                return Err(damaged(format!(
                    "{at}: its bytes {start}+{length} do not match the checksum written with them (CRC-32 {found:08x}, written {crc:08x})"
                )));
            }
        }
    }
    if total_rows != meta.file_metadata().num_rows() {
        return Err(damaged(format!(
            "the footer says {} rows in all and {total_rows} in its row groups",
            meta.file_metadata().num_rows()
        )));
    }
    Ok(Some(Verified {
        row_groups: groups,
        chunks: groups * names.len(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crc_goes_in_as_field_4_and_the_next_field_keeps_its_id() {
        // Data page, 8 and 6 bytes, then field 5 (delta 2, a struct) holding one i32 and its stop.
        let header = [
            0x15, 0x00, 0x15, 0x10, 0x15, 0x0c, 0x2c, 0x15, 0x02, 0x00, 0x00,
        ];
        // CRC 0xffffffff is -1 as i32: zigzag 1.
        assert_eq!(
            with_crc(&header, 0xffff_ffff).unwrap(),
            [0x15, 0x00, 0x15, 0x10, 0x15, 0x0c, 0x15, 0x01, 0x1c, 0x15, 0x02, 0x00, 0x00]
        );
        // 300 is zigzag 600: varint 0xd8 0x04.
        assert_eq!(
            with_crc(&header, 300).unwrap()[6..10],
            [0x15, 0xd8, 0x04, 0x1c]
        );
        // A header that already has field 4, or another layout, is refused.
        assert!(with_crc(&[0x15, 0x00, 0x15, 0x10, 0x15, 0x0c, 0x15, 0x01, 0x1c], 1).is_err());
        assert!(with_crc(&[0x15, 0x00, 0x16, 0x10], 1).is_err());
        assert!(with_crc(&[0x15, 0x00, 0x15, 0x10, 0x15], 1).is_err());
    }
}
