//! `quality` of a measured series far longer than memory: the file is read
//! twice, a part at a time ([`Parts`]), and the series is processed in
//! blocks of [`BLOCK`] samples with [`margin`] samples either side.
//!
//! The first pass checks the whole file (every message of a whole read,
//! nothing written) and finds its length, ends and spacing. The second
//! band-passes each block with its margins exactly as [`band_pass`] does a
//! whole series and keeps the block's own samples: the margins take up
//! what the block's cut ends leak into the bands. A series of at most
//! [`BLOCK`] samples is one block, so its results are those of
//! [`super::quality`] to the bit; a longer one differs from a whole-series
//! filter only by what leaks across more than a margin (some thousand
//! metres, against band edges of at most 200 m). Twists and versines need a
//! few metres either side of a sample, well inside the margins, and are
//! the same values. Memory holds one part, one block and its margins, and
//! one section's samples; the versines are written as each block is done.

use super::{band_pass, sd, twist, versines_at, QualityRow, VersineRow};
use crate::columns::irregularities::{Irr, WaveBand};
use crate::error::{Error, InputError};
use crate::geometry::Track;
use crate::irregularities::measured::{Layout, Parts};
use crate::irregularities::{Grid, Series};
use rayon::prelude::*;
use std::path::Path;

/// Samples of a block, without its margins.
pub const BLOCK: usize = 1 << 17;

/// Metres of margin a block is filtered with on either side (20 times the
/// longest band edge, 200 m).
const MARGIN_METRES: f64 = 4000.0;

/// The margin in samples at spacing `h`: [`MARGIN_METRES`], at most half a block.
fn margin(h: f64, block: usize) -> usize {
    ((MARGIN_METRES / h).ceil() as usize).clamp(64, block / 2)
}

/// What the first pass finds in a measured file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scan {
    /// The file.
    pub path: std::path::PathBuf,
    /// Number of samples.
    pub samples: usize,
    /// First and last station [m].
    pub stations: (f64, f64),
    /// Smallest and largest interval between samples [m].
    pub intervals: (f64, f64),
    /// The file lines of the first and last samples.
    pub lines: (u64, u64),
    /// The station column (1-based field).
    pub station_column: u64,
}

impl Scan {
    /// The mean spacing [m].
    pub fn spacing(&self) -> f64 {
        (self.stations.1 - self.stations.0) / (self.samples - 1) as f64
    }

    /// Whether the samples are equally spaced to 0.1 % ([`Series::is_uniform`]).
    pub fn is_uniform(&self) -> bool {
        let h = self.spacing();
        (self.intervals.1 - h).abs() <= 1e-3 * h && (self.intervals.0 - h).abs() <= 1e-3 * h
    }

    /// Refuses a series that does not cover the track's stations [start, end].
    pub fn check_covers(&self, start: f64, end: f64) -> Result<(), Error> {
        crate::irregularities::measured::check_covers(
            &self.path,
            self.stations,
            self.lines,
            self.station_column,
            (start, end),
        )
    }
}

/// The first pass over the file at `path`: every sample checked, the
/// file's extent found.
pub fn scan(path: &Path, layout: &Layout) -> Result<Scan, Error> {
    let mut parts = Parts::open(path, layout)?;
    let mut scan: Option<Scan> = None;
    let mut last = f64::NAN;
    while let Some(part) = parts.next_part()? {
        let st = &part.series.station;
        let Some(&first) = st.first() else { continue };
        let s = scan.get_or_insert_with(|| Scan {
            path: part.path.clone(),
            samples: 0,
            stations: (first, first),
            intervals: (f64::INFINITY, 0.0),
            lines: part.lines,
            station_column: part.station_column,
        });
        let mut previous = last;
        for &x in st {
            if previous.is_finite() {
                let d = x - previous;
                s.intervals = (s.intervals.0.min(d), s.intervals.1.max(d));
            }
            previous = x;
        }
        last = previous;
        s.samples += st.len();
        s.stations.1 = last;
        s.lines.1 = part.lines.1;
    }
    match scan {
        Some(s) if s.samples >= 2 => Ok(s),
        Some(s) => Err(InputError::new(
            path,
            s.lines.0,
            s.station_column,
            "1 sample(s): expected at least two rows under the header".to_string(),
        )
        .into()),
        // `Parts` has refused a file without samples already.
        None => Err(Error::Usage(format!("{}: no samples", path.display()))),
    }
}

/// The rail channels of a series kept as it goes by: station and vl, vr, ll, lr.
#[derive(Default)]
struct Buffer {
    /// Index in the whole series of the first sample held.
    first: usize,
    station: Vec<f64>,
    rails: [Vec<f64>; 4],
}

impl Buffer {
    fn len(&self) -> usize {
        self.station.len()
    }

    fn push(&mut self, part: &Series) {
        self.station.extend_from_slice(&part.station);
        for (r, ch) in self.rails.iter_mut().zip(Irr::RAILS) {
            r.extend_from_slice(part.channel(ch));
        }
    }

    /// Drops the samples before index `keep` of the whole series.
    fn drop_before(&mut self, keep: usize) {
        let n = keep.saturating_sub(self.first).min(self.len());
        self.station.drain(..n);
        for r in &mut self.rails {
            r.drain(..n);
        }
        self.first += n;
    }

    /// The samples [a, b) of the whole series, as a series.
    fn series(&self, a: usize, b: usize) -> Series {
        let (i, j) = (a - self.first, b - self.first);
        Series::from_rails(
            self.station[i..j].to_vec(),
            std::array::from_fn(|k| self.rails[k][i..j].to_vec()),
        )
    }
}

/// One section's samples of each band-passed rail channel and of the
/// gauge, kept until the section is done.
struct Section {
    index: usize,
    /// [channel][band] values, in order.
    values: Vec<Vec<Vec<f64>>>,
    gauge: Vec<f64>,
}

impl Section {
    fn new(index: usize) -> Section {
        Section {
            index,
            values: vec![vec![Vec::new(); 3]; 4],
            gauge: Vec::new(),
        }
    }

    /// Its standard deviations and gauge range into `row`.
    fn finish(self, row: &mut QualityRow) {
        row.samples = self.gauge.len();
        if self.gauge.is_empty() {
            return;
        }
        for (c, bands) in self.values.iter().enumerate() {
            for (b, y) in bands.iter().enumerate() {
                row.sd[c][b] = Some(sd(y));
            }
        }
        row.gauge = Some((
            self.gauge.iter().copied().fold(f64::INFINITY, f64::min),
            self.gauge.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ));
    }
}

/// The sections of `track` and which one a station lies in, as
/// [`super::quality`] cuts them.
struct Sections {
    start: f64,
    end: f64,
    length: f64,
    count: usize,
}

impl Sections {
    fn new(track: &Track, length: f64) -> Sections {
        let (start, end) = track.stations();
        let count = (((end - start) / length) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        Sections {
            start,
            end,
            length,
            count,
        }
    }

    fn bounds(&self, k: usize) -> (f64, f64) {
        let a = self.start + k as f64 * self.length;
        let b = match k + 1 == self.count {
            true => self.end,
            false => a + self.length,
        };
        (a, b)
    }

    fn inside(&self, k: usize, x: f64) -> bool {
        let (a, b) = self.bounds(k);
        x >= a && (x < b || (k + 1 == self.count && x <= b + 1e-9))
    }

    /// The section `x` lies in, if any.
    fn of(&self, x: f64) -> Option<usize> {
        let guess = ((x - self.start) / self.length).floor();
        if !guess.is_finite() || guess < -1.0 {
            return None;
        }
        let guess = guess.max(0.0) as usize;
        (guess.saturating_sub(1)..=(guess + 1).min(self.count - 1)).find(|&k| self.inside(k, x))
    }
}

/// `quality` of `track` with the measured series at `path` (scanned as
/// `scan`), read a part at a time: the rows of `<stem>.quality.csv`, and
/// the versine rows given to `versines` block by block, in order.
pub fn quality(
    track: &Track,
    path: &Path,
    layout: &Layout,
    scan: &Scan,
    options: &super::Options,
    versines: &mut dyn FnMut(&[VersineRow]) -> Result<(), Error>,
) -> Result<Vec<QualityRow>, Error> {
    quality_in_blocks(track, path, layout, scan, options, versines, BLOCK)
}

/// [`quality`] in blocks of `block` samples.
fn quality_in_blocks(
    track: &Track,
    path: &Path,
    layout: &Layout,
    scan: &Scan,
    options: &super::Options,
    versines: &mut dyn FnMut(&[VersineRow]) -> Result<(), Error>,
    block_size: usize,
) -> Result<Vec<QualityRow>, Error> {
    let n = scan.samples;
    let uniform = scan.is_uniform();
    let h = scan.spacing();
    let m = margin(h, block_size);
    // The equal intervals the band-pass needs: the series' own samples, or
    // the grid at its mean spacing ([`Series::resampled`]).
    let grid = Grid::new(scan.stations.0, scan.stations.1, h);
    let sections = Sections::new(track, options.section);
    let mut rows: Vec<QualityRow> = (0..sections.count)
        .map(|k| {
            let (start, end) = sections.bounds(k);
            QualityRow {
                start,
                end,
                samples: 0,
                sd: [[None; 3]; 4],
                twist_max: None,
                gauge: None,
            }
        })
        .collect();
    let mut open: Option<Section> = None;
    let mut parts = Parts::open(path, layout)?;
    let mut buffer = Buffer::default();
    let mut read_all = false;
    let (track_start, track_end) = track.stations();
    // Next grid point to band-pass (the non-uniform case).
    let mut next_k = 0usize;
    let blocks = n.div_ceil(block_size);
    for block in 0..blocks {
        let (a, b) = (block * block_size, ((block + 1) * block_size).min(n));
        let (lo, hi) = (a.saturating_sub(m), (b + m).min(n));
        while !read_all && buffer.first + buffer.len() < hi {
            match parts.next_part()? {
                Some(part) => buffer.push(&part.series),
                None => read_all = true,
            }
        }
        buffer.drop_before(lo);
        let series = buffer.series(lo, hi);
        let own = &series.station[a - lo..b - lo];
        // Twists and versines at the block's own samples on the track.
        let on_track: Vec<f64> = own
            .iter()
            .copied()
            .filter(|&x| x >= track_start - 1e-9 && x <= track_end + 1e-9)
            .collect();
        let twists: Vec<Option<f64>> = on_track
            .par_iter()
            .map(|&x| twist(track, Some(&series), x, options.twist_base))
            .collect();
        for (x, t) in on_track.iter().zip(&twists) {
            if let (Some(k), Some(t)) = (sections.of(*x), t) {
                let row = &mut rows[k];
                if row.twist_max.is_none_or(|(m, _)| t.abs() > m) {
                    row.twist_max = Some((t.abs(), *x));
                }
            }
        }
        versines(&versines_at(track, Some(&series), &on_track))?;
        // The band-passed samples of the block's own stretch: its own
        // samples, or the grid points before the next block's first sample,
        // band-passed with margins either side.
        let (resampled, keep) = match uniform {
            true => (series, a - lo..b - lo),
            false => {
                let limit = match b < n {
                    true => series.station[b - lo],
                    false => f64::INFINITY,
                };
                let first_own = next_k;
                while next_k < grid.len() && grid.station(next_k) < limit {
                    next_k += 1;
                }
                let gm = m / 2;
                let (g_lo, g_hi) = (first_own.saturating_sub(gm), (next_k + gm).min(grid.len()));
                let st: Vec<f64> = (g_lo..g_hi).map(|k| grid.station(k)).collect();
                let rails = Irr::RAILS.map(|ch| st.iter().map(|&x| series.at(ch, x)).collect());
                (
                    Series::from_rails(st, rails),
                    first_own - g_lo..next_k - g_lo,
                )
            }
        };
        let spacing = match uniform {
            true => h,
            false => grid.spacing(),
        };
        let channels = Irr::RAILS.map(|ch| resampled.channel(ch));
        let filtered = filter(&channels, spacing);
        sd_samples(
            &sections,
            &resampled.station[keep.clone()],
            &filtered,
            keep.start,
            &resampled.channel(Irr::Gauge)[keep],
            &mut open,
            &mut rows,
        );
    }
    if let Some(section) = open.take() {
        let k = section.index;
        section.finish(&mut rows[k]);
    }
    Ok(rows)
}

/// The four rail channels band-passed to their D1–D3: [channel][band][sample].
fn filter(channels: &[&[f64]; 4], h: f64) -> Vec<Vec<Vec<f64>>> {
    Irr::RAILS
        .par_iter()
        .zip(channels.par_iter())
        .map(|(&ch, y)| {
            let bands: Vec<(f64, f64)> = WaveBand::ALL
                .iter()
                .map(|b| b.wavelengths(ch.is_vertical()))
                .collect();
            band_pass(y, h, &bands)
        })
        .collect()
}

/// The band-passed samples `keep` of `filtered` (at `stations`, with the
/// gauge `gauge`) added to their sections; a section left behind is finished.
fn sd_samples(
    sections: &Sections,
    stations: &[f64],
    filtered: &[Vec<Vec<f64>>],
    offset: usize,
    gauge: &[f64],
    open: &mut Option<Section>,
    rows: &mut [QualityRow],
) {
    for (j, (&x, &g)) in stations.iter().zip(gauge).enumerate() {
        let Some(k) = sections.of(x) else { continue };
        if open.as_ref().is_none_or(|s| s.index != k) {
            if let Some(done) = open.take() {
                let i = done.index;
                done.finish(&mut rows[i]);
            }
            *open = Some(Section::new(k));
        }
        let section = open.as_mut().expect("opened");
        let i = offset + j;
        for (c, bands) in filtered.iter().enumerate() {
            for (b, y) in bands.iter().enumerate() {
                section.values[c][b].push(y[i]);
            }
        }
        section.gauge.push(g);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{read_table_text, SettingsOverride};

    /// A series of a few sines per rail, 20 km at `h`, as a file in `dir`;
    /// `jitter` moves every other station by that fraction of `h`.
    fn series_file(dir: &Path, h: f64, jitter: f64) -> std::path::PathBuf {
        let mut text =
            String::from("station,vertical_left,vertical_right,lateral_left,lateral_right\n");
        let n = (20000.0 / h) as usize;
        for i in 0..=n {
            let mut x = i as f64 * h;
            if i % 2 == 1 && i < n {
                x += jitter * h;
            }
            let w = |l: f64, p: f64| (std::f64::consts::TAU * x / l + p).sin();
            let v = [
                0.002 * w(7.0, 0.1) + 0.003 * w(41.0, 0.5) + 0.004 * w(120.0, 1.0),
                0.002 * w(11.0, 0.2) + 0.003 * w(53.0, 0.7) + 0.004 * w(97.0, 2.0),
                0.001 * w(13.0, 0.3) + 0.002 * w(61.0, 0.9) + 0.004 * w(180.0, 0.4),
                0.001 * w(17.0, 0.6) + 0.002 * w(33.0, 1.1) + 0.004 * w(150.0, 0.8),
            ];
            text.push_str(&format!("{x},{},{},{},{}\n", v[0], v[1], v[2], v[3]));
        }
        let path = dir.join("series.csv");
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn blocks_give_the_whole_series_twists_and_versines_and_its_sds_closely() {
        let dir = tempfile::tempdir().unwrap();
        // A tangent with a cant ramp: the versines' chords converge at once.
        let table = "s,curvature,superelevation\n0,0,0\n5000,0,0.1\n15000,0,0\n20000,0,0\n";
        let input =
            read_table_text(Path::new("t.csv"), "t", table, &SettingsOverride::default()).unwrap();
        let track = input.track();
        let options = super::super::Options::default();
        let layout = Layout::default();
        for jitter in [0.0, 0.3] {
            // At 4 m a block of 2000 samples has the full margins (4 km).
            let path = series_file(dir.path(), 4.0, jitter);
            let whole = crate::irregularities::measured::read(&path, &layout).unwrap();
            let expected = super::super::quality(&track, Some(&whole.series), &options);
            let expected_v = super::super::versines(&track, Some(&whole.series), 4.0);
            let scan = scan(&path, &layout).unwrap();
            assert_eq!(scan.samples, whole.series.len());
            assert_eq!(scan.is_uniform(), jitter == 0.0);
            for block in [1 << 20, 2000] {
                let mut got_v = Vec::new();
                let got = quality_in_blocks(
                    &track,
                    &path,
                    &layout,
                    &scan,
                    &options,
                    &mut |r| {
                        got_v.extend_from_slice(r);
                        Ok(())
                    },
                    block,
                )
                .unwrap();
                assert_eq!(got.len(), expected.len());
                assert_eq!(got_v.len(), expected_v.len());
                for (g, e) in got_v.iter().zip(&expected_v) {
                    assert_eq!(g.station, e.station);
                    for (a, b) in g.values.iter().zip(&e.values) {
                        match (a, b) {
                            // The chord's secant starts from another guess at a block's start.
                            (Some(a), Some(b)) => {
                                assert!((a - b).abs() <= 1e-11, "{a} {b}")
                            }
                            _ => assert_eq!(a, b),
                        }
                    }
                }
                for (g, e) in got.iter().zip(&expected) {
                    assert_eq!((g.start, g.end, g.samples), (e.start, e.end, e.samples));
                    // Twists are taken at the file's own samples (a non-uniform
                    // series' resampling would smooth them), as versines are.
                    let own = whole
                        .series
                        .station
                        .iter()
                        .filter(|&&x| x >= g.start && (x < g.end || g.end == 20000.0))
                        .filter_map(|&x| {
                            super::super::twist(&track, Some(&whole.series), x, 3.0)
                                .map(|t| (t.abs(), x))
                        })
                        .fold(None, |m: Option<(f64, f64)>, t| match m {
                            Some(m) if t.0 <= m.0 => Some(m),
                            _ => Some(t),
                        });
                    assert_eq!(g.twist_max, own);
                    if jitter == 0.0 {
                        assert_eq!(g.twist_max, e.twist_max);
                    }
                    assert_eq!(g.gauge, e.gauge);
                    for (gc, ec) in g.sd.iter().zip(&e.sd) {
                        for (a, b) in gc.iter().zip(ec) {
                            let (a, b) = (a.unwrap(), b.unwrap());
                            if block > scan.samples {
                                // One block: the whole series' own filter, to the bit.
                                assert_eq!(a, b);
                            } else {
                                assert!(
                                    (a / b - 1.0).abs() < 0.01,
                                    "block {block}, {}: {a} {b}",
                                    g.start
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}
