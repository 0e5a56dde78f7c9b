//! A run's time history as files, written while the loop runs (docs/assessment.md, "Time
//! histories"): a row at a stated interval of simulated time, or at every communication step
//! on request, as CSV and, with the `parquet` feature, as Parquet. Nothing of the history is
//! kept for the files, so a trace of any length is written at constant memory; the figures
//! draw from the run's own capped history ([`super::RunOptions::history_cap`]).
//!
//! The runner decides which samples are written ([`crosses`], the rule of its in-memory
//! history too) and hands them to a [`HistorySink`]; [`HistoryWriter`] is the one that writes
//! files, [`NoHistory`] the one that writes none.

use super::AssessError;
use super::report::{history_csv_header, history_csv_row};
use crate::cosim::Sample;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Default interval of the history files of a condition (built-in or from a file) \[s\]: as
/// fine as the figures' history (1 ms), which resolves the pressure rise and the piston's
/// return; ~30k rows per condition.
pub const CONDITION_EVERY_S: f64 = 1e-3;

/// Default interval of the history files of a trace \[s\]: 10 ms, the row interval of a
/// 100 Hz logger and so of the measured input itself; a trace is long (an hour is 360k rows,
/// ~90 MB of CSV at this interval, ten times that at 1 ms).
pub const TRACE_EVERY_S: f64 = 10e-3;

/// A history file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HistoryFormat {
    /// Comma-separated text, 7 significant digits ([`super::report::history_csv`]).
    Csv,
    /// Apache Parquet: one DOUBLE column per CSV column, full f64 precision, Snappy-compressed
    /// row groups of [`ROW_GROUP_ROWS`] rows. Needs the `parquet` feature (on by default).
    Parquet,
}

impl HistoryFormat {
    pub fn extension(self) -> &'static str {
        match self {
            HistoryFormat::Csv => "csv",
            HistoryFormat::Parquet => "parquet",
        }
    }

    /// Whether this build can write the format.
    pub fn available(self) -> bool {
        match self {
            HistoryFormat::Csv => true,
            HistoryFormat::Parquet => cfg!(feature = "parquet"),
        }
    }
}

/// How a run's history files are written. The runner writes to the sink it is given; the
/// caller that opens a [`HistoryWriter`] reads these, and so does the report.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryOut {
    /// Interval of the rows \[s\] of simulated time, rounded to whole steps (of h_min with the
    /// variable-step master); 0: every communication step; None: [`CONDITION_EVERY_S`] or
    /// [`TRACE_EVERY_S`].
    pub every_s: Option<f64>,
    /// The files written, one per format (at least one).
    pub formats: Vec<HistoryFormat>,
}

impl Default for HistoryOut {
    fn default() -> Self {
        Self {
            every_s: None,
            formats: vec![HistoryFormat::Csv],
        }
    }
}

impl HistoryOut {
    /// The interval \[s\] of a condition's (`trace` false) or a trace's files; 0 = every step.
    pub fn interval_s(&self, trace: bool) -> f64 {
        self.every_s.unwrap_or(if trace {
            TRACE_EVERY_S
        } else {
            CONDITION_EVERY_S
        })
    }

    /// The interval in ticks of `step_s` (1: every step).
    pub fn every_ticks(&self, trace: bool, step_s: f64) -> u64 {
        ((self.interval_s(trace) / step_s).round() as u64).max(1)
    }

    /// A finite interval >= 0 and at least one format, each one this build writes.
    pub fn validate(&self) -> Result<(), AssessError> {
        let bad = |m: String| Err(AssessError::Parameter(m));
        if let Some(s) = self.every_s {
            if !(s.is_finite() && s >= 0.0) {
                return bad(format!(
                    "--history-every {s}: expected a finite number of seconds >= 0 (0: every \
                     step)"
                ));
            }
        }
        if self.formats.is_empty() {
            return bad("--history-format: none given (csv, parquet)".into());
        }
        if let Some(f) = self.formats.iter().find(|f| !f.available()) {
            return bad(format!(
                "--history-format {}: this build has no `parquet` feature",
                f.extension()
            ));
        }
        Ok(())
    }

    /// The interval in words for the report: "a row every 10 ms of simulated time" or "a row
    /// every communication step".
    pub fn interval_text(&self, trace: bool, step_s: f64) -> String {
        let ticks = self.every_ticks(trace, step_s);
        if self.interval_s(trace) == 0.0 || ticks == 1 {
            "a row every communication step".into()
        } else {
            // Rounded to 1 ns: 100 × 1e-4 s is not 10 ms exactly in binary.
            let ms = (ticks as f64 * step_s * 1e9).round() * 1e-6;
            format!("a row every {ms} ms of simulated time")
        }
    }
}

/// The rule of both histories: a sample is kept when its step reaches or passes a multiple
/// of `every` ticks (the step went from tick `before` to tick `after`).
pub fn crosses(before: u64, after: u64, every: u64) -> bool {
    after / every > before / every
}

/// Where the runner writes the history rows it selects.
pub trait HistorySink {
    /// The interval of the rows in ticks (units of h_min; 1: every step).
    fn every_ticks(&self) -> u64;
    /// Write one row.
    fn write(&mut self, s: &Sample) -> Result<(), AssessError>;
}

/// The sink of a run that writes no history files.
pub struct NoHistory;

impl HistorySink for NoHistory {
    fn every_ticks(&self) -> u64 {
        u64::MAX
    }
    fn write(&mut self, _: &Sample) -> Result<(), AssessError> {
        Ok(())
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> AssessError {
    AssessError::Io(format!("{}: {e}", path.display()))
}

/// A file written under `<path>.part` and renamed to `path` once complete, so a run that fails
/// leaves its rows up to the failure in the `.part` file and never a file that looks whole.
struct PartFile {
    path: PathBuf,
    part: PathBuf,
}

impl PartFile {
    fn create(path: PathBuf) -> Result<(Self, std::fs::File), AssessError> {
        let mut part = path.clone().into_os_string();
        part.push(".part");
        let part = PathBuf::from(part);
        let file = std::fs::File::create(&part).map_err(|e| io_err(&part, e))?;
        Ok((Self { path, part }, file))
    }

    fn commit(self) -> Result<PathBuf, AssessError> {
        std::fs::rename(&self.part, &self.path).map_err(|e| io_err(&self.path, e))?;
        Ok(self.path)
    }
}

struct CsvFile {
    file: PartFile,
    out: std::io::BufWriter<std::fs::File>,
    row: String,
}

impl CsvFile {
    fn create(path: PathBuf) -> Result<Self, AssessError> {
        let (file, f) = PartFile::create(path)?;
        let mut out = std::io::BufWriter::with_capacity(1 << 16, f);
        out.write_all(history_csv_header().as_bytes())
            .map_err(|e| io_err(&file.part, e))?;
        Ok(Self {
            file,
            out,
            row: String::with_capacity(512),
        })
    }

    fn write(&mut self, s: &Sample) -> Result<(), AssessError> {
        self.row.clear();
        history_csv_row(&mut self.row, s);
        self.out
            .write_all(self.row.as_bytes())
            .map_err(|e| io_err(&self.file.part, e))
    }

    fn finish(mut self) -> Result<PathBuf, AssessError> {
        self.out.flush().map_err(|e| io_err(&self.file.part, e))?;
        drop(self.out);
        self.file.commit()
    }
}

/// Rows per Parquet row group: the rows buffered in memory (19 columns × 8 B × 16384 =
/// 2.5 MB) before a row group is written.
pub const ROW_GROUP_ROWS: usize = 16_384;

#[cfg(feature = "parquet")]
mod parquet_file {
    use super::{AssessError, PartFile, ROW_GROUP_ROWS, Sample, io_err};
    use crate::assess::report::{HISTORY_COLUMNS, history_values};
    use parquet::basic::{Compression, Repetition, Type as Physical};
    use parquet::data_type::DoubleType;
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;
    use std::path::PathBuf;
    use std::sync::Arc;

    type Writer = SerializedFileWriter<std::io::BufWriter<std::fs::File>>;

    /// A Parquet history: the columns of [`HISTORY_COLUMNS`], REQUIRED DOUBLE, written a row
    /// group at a time.
    pub(super) struct ParquetFile {
        file: PartFile,
        writer: Writer,
        /// The rows of the row group being filled, by column.
        columns: Vec<Vec<f64>>,
    }

    fn pq_err(file: &PartFile, e: parquet::errors::ParquetError) -> AssessError {
        io_err(&file.part, e)
    }

    impl ParquetFile {
        pub(super) fn create(path: PathBuf) -> Result<Self, AssessError> {
            let (file, f) = PartFile::create(path)?;
            let fields = HISTORY_COLUMNS
                .iter()
                .map(|name| {
                    Type::primitive_type_builder(name, Physical::DOUBLE)
                        .with_repetition(Repetition::REQUIRED)
                        .build()
                        .map(Arc::new)
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| pq_err(&file, e))?;
            let schema = Type::group_type_builder("history")
                .with_fields(fields)
                .build()
                .map_err(|e| pq_err(&file, e))?;
            let props = WriterProperties::builder()
                .set_compression(Compression::SNAPPY)
                // Doubles rarely repeat: a dictionary costs time and falls back to plain.
                .set_dictionary_enabled(false)
                .set_created_by(format!("sealdrag {}", env!("CARGO_PKG_VERSION")))
                .build();
            let out = std::io::BufWriter::with_capacity(1 << 16, f);
            let writer = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(props))
                .map_err(|e| pq_err(&file, e))?;
            let columns = (0..HISTORY_COLUMNS.len())
                .map(|_| Vec::with_capacity(ROW_GROUP_ROWS))
                .collect();
            Ok(Self {
                file,
                writer,
                columns,
            })
        }

        pub(super) fn write(&mut self, s: &Sample) -> Result<(), AssessError> {
            for (c, v) in self.columns.iter_mut().zip(history_values(s)) {
                c.push(v);
            }
            if self.columns[0].len() >= ROW_GROUP_ROWS {
                self.flush_group()?;
            }
            Ok(())
        }

        /// Write the buffered rows as one row group (nothing when there are none).
        fn flush_group(&mut self) -> Result<(), AssessError> {
            if self.columns[0].is_empty() {
                return Ok(());
            }
            let err = |e| io_err(&self.file.part, e);
            let mut group = self.writer.next_row_group().map_err(err)?;
            for values in &self.columns {
                let Some(mut col) = group.next_column().map_err(err)? else {
                    return Err(AssessError::Io(format!(
                        "{}: the schema has fewer columns than the history",
                        self.file.part.display()
                    )));
                };
                col.typed::<DoubleType>()
                    .write_batch(values, None, None)
                    .map_err(err)?;
                col.close().map_err(err)?;
            }
            group.close().map_err(err)?;
            for c in &mut self.columns {
                c.clear();
            }
            Ok(())
        }

        pub(super) fn finish(mut self) -> Result<PathBuf, AssessError> {
            self.flush_group()?;
            self.writer.close().map_err(|e| pq_err(&self.file, e))?;
            self.file.commit()
        }
    }
}

/// The history files of one run: `<dir>/<stem>.csv` and/or `<dir>/<stem>.parquet`, each
/// written under `.part` until [`HistoryWriter::finish`].
pub struct HistoryWriter {
    every: u64,
    csv: Option<CsvFile>,
    #[cfg(feature = "parquet")]
    parquet: Option<parquet_file::ParquetFile>,
}

impl HistoryWriter {
    /// Open the files of `formats` for the run `stem` (a file-name-safe name) in `dir`, with
    /// rows every `every_ticks` ticks ([`HistoryOut::every_ticks`]).
    pub fn create(
        dir: &Path,
        stem: &str,
        every_ticks: u64,
        formats: &[HistoryFormat],
    ) -> Result<Self, AssessError> {
        let path = |f: HistoryFormat| dir.join(format!("{stem}.{}", f.extension()));
        let csv = if formats.contains(&HistoryFormat::Csv) {
            Some(CsvFile::create(path(HistoryFormat::Csv))?)
        } else {
            None
        };
        let parquet = formats.contains(&HistoryFormat::Parquet);
        #[cfg(not(feature = "parquet"))]
        if parquet {
            return Err(AssessError::Parameter(
                "history format parquet: this build has no `parquet` feature".into(),
            ));
        }
        Ok(Self {
            every: every_ticks.max(1),
            csv,
            #[cfg(feature = "parquet")]
            parquet: if parquet {
                Some(parquet_file::ParquetFile::create(path(
                    HistoryFormat::Parquet,
                ))?)
            } else {
                None
            },
        })
    }

    /// Close the files (the last Parquet row group, the footer) and give them their names;
    /// returns their paths.
    pub fn finish(self) -> Result<Vec<PathBuf>, AssessError> {
        let mut done = Vec::new();
        if let Some(c) = self.csv {
            done.push(c.finish()?);
        }
        #[cfg(feature = "parquet")]
        if let Some(p) = self.parquet {
            done.push(p.finish()?);
        }
        Ok(done)
    }
}

impl HistorySink for HistoryWriter {
    fn every_ticks(&self) -> u64 {
        self.every
    }

    fn write(&mut self, s: &Sample) -> Result<(), AssessError> {
        if let Some(c) = &mut self.csv {
            c.write(s)?;
        }
        #[cfg(feature = "parquet")]
        if let Some(p) = &mut self.parquet {
            p.write(s)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule keeps one sample per interval whatever the step lengths: steps of 3 ticks with
    /// an interval of 10 keep the steps ending at 12, 21, 30 (the first at or past 10, 20, 30).
    #[test]
    fn crosses_keeps_the_step_that_reaches_or_passes_each_multiple() {
        let kept: Vec<u64> = (0..11u64)
            .filter(|k| crosses(3 * k, 3 * (k + 1), 10))
            .map(|k| 3 * (k + 1))
            .collect();
        assert_eq!(kept, [12, 21, 30]);
        // Interval 1: every step, whatever its length.
        assert!((0..50u64).all(|k| crosses(k * k, (k + 1) * (k + 1), 1)));
    }

    #[test]
    fn intervals_round_to_whole_steps_and_zero_is_every_step() {
        let h = 1e-4;
        let d = HistoryOut::default();
        assert_eq!(d.every_ticks(false, h), 10);
        assert_eq!(d.every_ticks(true, h), 100);
        let every = |s: f64| HistoryOut {
            every_s: Some(s),
            ..HistoryOut::default()
        };
        assert_eq!(every(0.0).every_ticks(true, h), 1);
        assert_eq!(every(0.00026).every_ticks(true, h), 3);
        assert_eq!(
            every(0.0).interval_text(true, h),
            "a row every communication step"
        );
        assert_eq!(
            d.interval_text(true, h),
            "a row every 10 ms of simulated time"
        );
        assert!(every(-1.0).validate().is_err());
        assert!(every(f64::NAN).validate().is_err());
        let none = HistoryOut {
            formats: Vec::new(),
            ..HistoryOut::default()
        };
        assert!(none.validate().is_err());
    }
}
