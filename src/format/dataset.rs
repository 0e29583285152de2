//! A batch's Parquet outputs as one Hive-partitioned dataset (`convert
//! --dataset`): `<table>/line=<name>/part-0.parquet` for each table
//! (`nodes`, `joints`, and `rails`, `rail_joints` with the rails) and each
//! output name, beside the per-file `<name>.<table>.parquet`. DuckDB,
//! polars, pyarrow and Spark read a table's folder as one table whose `line`
//! column is the partition's name.
//!
//! A partition file holds the very bytes of the per-file output: it is a
//! second name of the same staged file (a hard link) where the file system
//! allows, else a copy, so the dataset costs neither a second encoding nor,
//! mostly, the disk space twice. Like every output it is staged and renamed
//! into place with its set.

use crate::build::OutputOptions;
use crate::error::Error;
use crate::format::OutputSet;
use std::path::{Path, PathBuf};

/// The name of the partition column.
pub const PARTITION_COLUMN: &str = "line";

/// The file of each partition.
pub const PART_FILE: &str = "part-0.parquet";

/// `name` as a Hive partition value in a path: the characters Hive and Spark
/// escape (`FileUtils.escapePathName`: controls, `"#%'*/:=?\{[]^` and DEL,
/// and on Windows also space and `<>|`, escaped here on every platform so a
/// dataset copies anywhere) written `%XX` in upper-case hex of their byte;
/// everything else, non-ASCII letters included, as it is. Readers decode it
/// back to `name`. An empty name is Hive's `__HIVE_DEFAULT_PARTITION__`,
/// which no output name is.
pub fn escape_partition_value(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        let escaped = c.is_ascii_control()
            || matches!(
                c,
                '"' | '#'
                    | '%'
                    | '\''
                    | '*'
                    | '/'
                    | ':'
                    | '='
                    | '?'
                    | '\\'
                    | '{'
                    | '['
                    | ']'
                    | '^'
                    | ' '
                    | '<'
                    | '>'
                    | '|'
            );
        if escaped {
            out.push_str(&format!("%{:02X}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// The partition file of `table` (`nodes`, `joints`, …) for the output `name` in `dir`.
pub fn partition_path(dir: &Path, table: &str, name: &str) -> PathBuf {
    dir.join(table)
        .join(format!(
            "{PARTITION_COLUMN}={}",
            escape_partition_value(name)
        ))
        .join(PART_FILE)
}

/// The per-file Parquet outputs of `name` in `dir` under `output`, each with
/// its partition file: (`<name>.<table>.parquet`, `<table>/line=<name>/part-0.parquet`).
pub fn partitions(name: &str, dir: &Path, output: &OutputOptions) -> Vec<(PathBuf, PathBuf)> {
    crate::build::output_paths(name, dir, output)
        .into_iter()
        .filter_map(|file| {
            let file_name = file.file_name()?.to_str()?;
            let table = file_name
                .strip_prefix(name)?
                .strip_prefix('.')?
                .strip_suffix(".parquet")?;
            let part = partition_path(dir, table, name);
            Some((file, part))
        })
        .collect()
}

/// Stages in `set` the partition files of the outputs `names`, whose
/// per-file Parquet outputs `set` has staged already.
pub fn stage_partitions<'n>(
    set: &mut OutputSet<'_>,
    names: impl IntoIterator<Item = &'n str>,
    output: &OutputOptions,
    source: &str,
) -> Result<(), Error> {
    let dir = set.dir().to_path_buf();
    for name in names {
        let pairs = partitions(name, &dir, output);
        let parts: Vec<PathBuf> = pairs.iter().map(|(_, part)| part.clone()).collect();
        set.claim(&parts, source)?;
        for (file, part) in &pairs {
            set.stage_same_bytes(part, file)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_values_are_escaped_as_hive_escapes_them() {
        assert_eq!(escape_partition_value("line_b.up-1"), "line_b.up-1");
        assert_eq!(
            escape_partition_value("a b=c/d%e:f"),
            "a%20b%3Dc%2Fd%25e%3Af"
        );
        assert_eq!(escape_partition_value("café\t#1"), "café%09%231");
        assert_eq!(escape_partition_value("x\u{7f}"), "x%7F");
        // Distinct names stay distinct: `%` itself is escaped.
        assert_ne!(
            escape_partition_value("a%20b"),
            escape_partition_value("a b")
        );
    }

    #[test]
    fn every_parquet_table_has_a_partition() {
        let output = OutputOptions {
            formats: vec![crate::build::Format::Csv, crate::build::Format::Parquet],
            rails: true,
            ..OutputOptions::default()
        };
        let dir = Path::new("out");
        let pairs = partitions("t.a b", dir, &output);
        let shown: Vec<(String, String)> = pairs
            .iter()
            .map(|(f, p)| (f.display().to_string(), p.display().to_string()))
            .collect();
        assert_eq!(
            shown,
            [
                (
                    "out/t.a b.nodes.parquet",
                    "out/nodes/line=t.a%20b/part-0.parquet"
                ),
                (
                    "out/t.a b.joints.parquet",
                    "out/joints/line=t.a%20b/part-0.parquet"
                ),
                (
                    "out/t.a b.rails.parquet",
                    "out/rails/line=t.a%20b/part-0.parquet"
                ),
                (
                    "out/t.a b.rail_joints.parquet",
                    "out/rail_joints/line=t.a%20b/part-0.parquet"
                ),
            ]
            .map(|(a, b)| (a.to_string(), b.to_string()))
        );
    }
}
