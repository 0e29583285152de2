//! `--format parquet`: the files read back with the Parquet crate's own
//! reader hold the CSV's columns and values, bit for bit, with their units.

mod util;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::path::Path;
use util::{data, read, trackprep};

/// Every row of a Parquet file as (column names, fields).
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<Field>>) {
    let reader = SerializedFileReader::try_from(path).unwrap();
    let names = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let rows = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| {
            r.unwrap()
                .into_columns()
                .into_iter()
                .map(|(_, f)| f)
                .collect()
        })
        .collect();
    (names, rows)
}

/// Asserts that `parquet` holds the rows of `csv`: numbers bit for bit, empty fields as nulls.
fn assert_same_table(parquet: &Path, csv: &Path) {
    let (names, rows) = rows(parquet);
    let text = read(csv);
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), names.join(","));
    let lines: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), lines.len());
    for (i, (row, line)) in rows.iter().zip(&lines).enumerate() {
        for ((field, text), name) in row.iter().zip(line.split(',')).zip(&names) {
            let same = match field {
                Field::Null => text.is_empty(),
                Field::Double(v) => text
                    .parse::<f64>()
                    .is_ok_and(|t| t.to_bits() == v.to_bits()),
                Field::Long(v) => text.parse::<i64>() == Ok(*v),
                Field::Str(s) => s == text,
                other => panic!("{name}: unexpected field {other:?}"),
            };
            assert!(
                same,
                "row {i}, {name}: {field:?} against the CSV's `{text}`"
            );
        }
    }
}

#[test]
fn parquet_files_hold_the_csv_values_with_their_units() {
    let out = tempfile::tempdir().unwrap();
    trackprep()
        .args([
            "build",
            "--format",
            "csv,parquet",
            "--spacing",
            "0.0005",
            "-q",
            "--out",
        ])
        .arg(out.path())
        .arg(data("table1.toml"))
        .assert()
        .success();
    let dir = out.path();
    assert_same_table(
        &dir.join("table1.nodes.parquet"),
        &dir.join("table1.nodes.csv"),
    );
    assert_same_table(
        &dir.join("table1.joints.parquet"),
        &dir.join("table1.joints.csv"),
    );
    // 76.2 m at 0.5 mm is 152,403 nodes: two row groups, each of whole mesh chunks.
    let reader =
        SerializedFileReader::try_from(dir.join("table1.nodes.parquet").as_path()).unwrap();
    assert_eq!(reader.metadata().num_row_groups(), 2);
    let meta = reader.metadata().file_metadata();
    assert!(meta.num_rows() > 150_000);
    let kv: Vec<(String, String)> = meta
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
        .collect();
    for (key, value) in [
        ("c_h.unit", "1/m"),
        ("psi.unit", "rad"),
        ("balance_speed_frenet.unit", "m/s"),
    ] {
        assert!(
            kv.contains(&(key.to_string(), value.to_string())),
            "{key} = {value} in {kv:?}"
        );
    }
}

#[test]
fn convert_writes_parquet_beside_the_table() {
    let out = tempfile::tempdir().unwrap();
    trackprep()
        .args(["convert", "--format", "parquet", "-q", "--out"])
        .arg(out.path())
        .arg(data("surveys/si.csv"))
        .assert()
        .success();
    assert_eq!(
        util::files_in(out.path()),
        ["si.joints.parquet", "si.nodes.parquet", "si.table.csv"]
    );
}

#[test]
fn export_turns_parquet_back_into_the_csv_byte_for_byte() {
    let out = tempfile::tempdir().unwrap();
    let (dir, back) = (out.path().join("built"), out.path().join("back"));
    trackprep()
        .args(["build", "--format", "csv,parquet", "-q", "--out"])
        .arg(&dir)
        .arg(data("table1.toml"))
        .assert()
        .success();
    for name in ["table1.nodes", "table1.joints"] {
        trackprep()
            .args(["export", "-q", "--out"])
            .arg(&back)
            .arg(dir.join(format!("{name}.parquet")))
            .assert()
            .success();
        assert_eq!(
            std::fs::read(back.join(format!("{name}.csv"))).unwrap(),
            std::fs::read(dir.join(format!("{name}.csv"))).unwrap(),
            "{name}.csv"
        );
    }
    // A truncated file is refused by name, and leaves nothing behind.
    let whole = std::fs::read(dir.join("table1.nodes.parquet")).unwrap();
    let cut = out.path().join("cut.nodes.parquet");
    std::fs::write(&cut, &whole[..whole.len() / 2]).unwrap();
    let empty = out.path().join("empty");
    let result = trackprep()
        .args(["export", "--out"])
        .arg(&empty)
        .arg(&cut)
        .assert()
        .code(2);
    let stderr = util::stderr(result.get_output());
    assert!(
        stderr.contains("cut.nodes.parquet") && stderr.contains("not a readable Parquet file"),
        "{stderr}"
    );
    assert!(!empty.exists() || util::files_in(&empty).is_empty());
}

#[test]
fn inspect_describes_a_parquet_file_from_its_footer() {
    let out = tempfile::tempdir().unwrap();
    trackprep()
        .args(["build", "--format", "parquet", "-q", "--out"])
        .arg(out.path())
        .arg(data("table1.toml"))
        .assert()
        .success();
    let text = String::from_utf8(
        trackprep()
            .arg("inspect")
            .arg(out.path().join("table1.nodes.parquet"))
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert!(
        text.contains("Parquet nodes table written by trackprep"),
        "{text}"
    );
    assert!(text.contains("79 rows in 1 row group,"), "{text}");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("balance_speed_track "))
        .unwrap();
    // The track balance speed is undefined where C_H = 0: the 31 tangent nodes and the spiral's first, at 30.48 m.
    assert!(
        line.contains(" 32 nulls") && line.ends_with("m/s"),
        "{line}"
    );
}
