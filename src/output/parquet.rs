//! `<name>.nodes.parquet` and `<name>.joints.parquet`: the columns of the
//! CSV files with their types (float64, the segment and joint indices as
//! int64, kinds as dictionary-encoded strings, undefined values as nulls),
//! each column's unit and meaning in the file's key-value metadata.
//!
//! Written with the Apache Parquet crate's column writers, one row group of
//! [`ROW_GROUP_NODES`] nodes at a time, so memory does not grow with the node
//! count; the values are those of the CSV ([`crate::columns::as_written`]).

use crate::columns::{ColumnType, NodeColumns, NODE_COLUMNS};
use crate::error::{Error, InputError};
use crate::mesh::Mesh;
use crate::output::csv::{joint_columns, JointValues, WriteStats};
use crate::report::JointRow;
use bytes::Bytes;
use parquet::basic::{Compression, Encoding, LogicalType, Repetition, Type as Physical, ZstdLevel};
use parquet::column::writer::{
    get_column_writer, get_typed_column_writer_mut, ColumnCloseResult, ColumnWriter,
    ColumnWriterImpl,
};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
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

/// One column chunk encoded and compressed into memory by `write`: its
/// bytes and what closing its writer returned, for
/// [`parquet::file::writer::SerializedRowGroupWriter::append_column`].
fn encode_column(
    descr: ColumnDescPtr,
    props: &WriterPropertiesPtr,
    write: impl FnOnce(&mut ColumnWriter<'_>) -> Result<(), ParquetError>,
) -> Result<(Bytes, ColumnCloseResult), ParquetError> {
    let mut sink = TrackedWrite::new(Vec::new());
    let mut col = get_column_writer(
        descr,
        props.clone(),
        Box::new(SerializedPageWriter::new(&mut sink)),
    );
    write(&mut col)?;
    let close = col.close()?;
    Ok((Bytes::from(sink.into_inner()?), close))
}

/// Whether a schema column may hold nulls.
fn is_optional(field: &Type) -> bool {
    field.get_basic_info().repetition() == Repetition::OPTIONAL
}

/// Writes the footer; returns the size of the whole file.
fn finish(mut writer: SerializedFileWriter<&mut (dyn Write + Send)>) -> io::Result<u64> {
    writer.finish().map_err(io_error)?;
    Ok(writer.bytes_written() as u64)
}

/// The key-value metadata of the node file: `<column>.unit` and
/// `<column>.description` for every column, and what wrote it.
fn node_metadata() -> Vec<KeyValue> {
    let mut kv = vec![KeyValue::new(
        "trackprep.file".to_string(),
        "nodes".to_string(),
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

/// Writes the node file of `mesh` to `out`, a row group at a time (its
/// chunks computed in parallel, then its columns encoded and compressed in
/// parallel); `progress` gets the rows written so far.
pub fn write_nodes(
    mesh: &Mesh<'_>,
    out: &mut (dyn Write + Send),
    progress: &(dyn Fn(u64) + Sync),
) -> io::Result<WriteStats> {
    let fields = NODE_COLUMNS
        .iter()
        .map(|c| match c.kind {
            ColumnType::Number => field(c.name, Physical::DOUBLE, false, false),
            ColumnType::Optional => field(c.name, Physical::DOUBLE, true, false),
            ColumnType::Segment => field(c.name, Physical::INT64, false, false),
            ColumnType::Kind => field(c.name, Physical::BYTE_ARRAY, false, true),
        })
        .collect();
    let mut writer = file_writer(out, "nodes", fields, node_metadata())?;
    let ranges: Vec<_> = mesh.chunk_ranges().collect();
    let per_group = ROW_GROUP_NODES / crate::mesh::CHUNK_NODES;
    let kinds: Vec<ByteArray> = ["tangent", "spiral", "curve"]
        .iter()
        .map(|k| ByteArray::from(*k))
        .collect();
    let mut rows = 0;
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
                            .map(|k| kinds[*k as usize].clone())
                            .collect();
                        get_typed_column_writer_mut::<ByteArrayType>(col)
                            .write_batch(&v, None, None)
                            .map(|_| ())
                    }
                })
            })
            .collect();
        let mut rg = writer.next_row_group().map_err(io_error)?;
        for column in encoded {
            let (bytes, close) = column.map_err(io_error)?;
            rg.append_column(&bytes, close).map_err(io_error)?;
        }
        rg.close().map_err(io_error)?;
        rows += columns.len();
        progress(rows as u64);
    }
    Ok(WriteStats {
        rows,
        bytes: finish(writer)?,
    })
}

/// Writes the joints report to `out` as one row group.
pub fn write_joints(joints: &[JointRow], out: &mut (dyn Write + Send)) -> io::Result<WriteStats> {
    let columns = joint_columns(joints);
    let fields: Vec<Arc<Type>> = columns
        .iter()
        .map(|(name, values)| match values {
            JointValues::Index(_) => field(name, Physical::INT64, false, false),
            JointValues::Number(_) => field(name, Physical::DOUBLE, name != "s", false),
            JointValues::Text(_) => {
                field(name, Physical::BYTE_ARRAY, !name.ends_with("_kind"), true)
            }
        })
        .collect();
    let mut metadata = vec![KeyValue::new(
        "trackprep.file".to_string(),
        "joints".to_string(),
    )];
    for (name, unit) in [
        ("s", "m"),
        ("station", "m"),
        ("closure_position", "m"),
        ("closure_direction", "rad"),
    ] {
        metadata.push(KeyValue::new(format!("{name}.unit"), unit.to_string()));
    }
    for q in &crate::report::QUANTITIES {
        metadata.push(KeyValue::new(
            format!("{}.unit", q.name),
            q.unit.to_string(),
        ));
        metadata.push(KeyValue::new(
            format!("{}.description", q.name),
            format!(
                "{}: columns {n}_left, {n}_right, {n}_jump",
                q.description,
                n = q.name
            ),
        ));
    }
    let mut writer = file_writer(out, "joints", fields.clone(), metadata)?;
    let mut rg = writer.next_row_group().map_err(io_error)?;
    for ((_, values), field) in columns.iter().zip(&fields) {
        let optional = is_optional(field);
        let mut col = rg
            .next_column()
            .map_err(io_error)?
            .expect("a column per field");
        match values {
            JointValues::Index(v) => {
                let v: Vec<i64> = v.iter().map(|&i| i as i64).collect();
                col.typed::<Int64Type>()
                    .write_batch(&v, None, None)
                    .map(|_| ())
            }
            JointValues::Number(v) => write_doubles(col.typed(), v, optional),
            JointValues::Text(v) => {
                let present: Vec<ByteArray> = v
                    .iter()
                    .flatten()
                    .map(|t| ByteArray::from(t.as_str()))
                    .collect();
                let levels: Vec<i16> = v.iter().map(|t| i16::from(t.is_some())).collect();
                col.typed::<ByteArrayType>()
                    .write_batch(&present, optional.then_some(&levels[..]), None)
                    .map(|_| ())
            }
        }
        .map_err(io_error)?;
        col.close().map_err(io_error)?;
    }
    rg.close().map_err(io_error)?;
    Ok(WriteStats {
        rows: joints.len(),
        bytes: finish(writer)?,
    })
}

/// Opens a Parquet file for reading; a file that is not one is refused by name.
pub fn open(path: &Path, file: File) -> Result<SerializedFileReader<File>, Error> {
    SerializedFileReader::new(file).map_err(|e| {
        InputError::new(path, 0, 0, format!("not a readable Parquet file: {e}")).into()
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
