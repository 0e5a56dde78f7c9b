//! Reading driving logs: named-column CSV, the Keskin OBD-II trips, the ADVISOR cycles.
//!
//! Row policy (issues 6, 15): a row that is non-numeric, has the wrong number of fields, a
//! non-finite value, a negative speed, or the same time as the previous kept row is skipped and
//! reported as `file:line: reason`; nothing is dropped without a count. A time *before* the
//! previous kept row (the logger restarted, or several trips were written to one file) starts
//! a new trip: one file gives one [`Log`] per trip, and no row after the restart is lost. A
//! file with a missing required column, or fewer than two usable rows, is an error.

use super::ConditionsError;
use std::path::{Path, PathBuf};

/// Input format of a log file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    /// CSV if the first line is a header of names, else whitespace columns t, v\[, a\].
    Auto,
    /// Comma-separated with a header: `time_s`, `speed_kmh`, optional `accel_mps2`, `pedal_mm`,
    /// `pressure_mpa` (any order, extra columns ignored).
    Csv,
    /// Keskin et al. OBD-II trips: whitespace-separated t \[s\], v \[km/h\], a \[m/s²\], no header.
    Keskin,
    /// NREL ADVISOR cycles: CSV `time_s,speed_kmh` with a header (read as `csv`).
    Advisor,
}

/// One driving log, time ascending, SI-ish units named in the fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    pub name: String,
    pub t_s: Vec<f64>,
    pub v_kmh: Vec<f64>,
    pub a_mps2: Option<Vec<f64>>,
    pub pedal_mm: Option<Vec<f64>>,
    pub pressure_mpa: Option<Vec<f64>>,
}

impl Log {
    pub fn len(&self) -> usize {
        self.t_s.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Checks what [`parse_log`] guarantees, for logs built in code: every channel as long as
    /// `t_s`, every value finite, time strictly increasing, speed and pedal travel ≥ 0.
    /// The pipeline indexes channels by the sample index of `t_s`, so a shorter channel would
    /// otherwise be an out-of-bounds panic and a NaN would reach the eigen-solver.
    pub fn validate(&self) -> Result<(), ConditionsError> {
        let bad = |what: String| Err(ConditionsError::Input(format!("{}: {what}", self.name)));
        let n = self.t_s.len();
        let chans = [
            ("speed", Some(&self.v_kmh)),
            ("acceleration", self.a_mps2.as_ref()),
            ("pedal", self.pedal_mm.as_ref()),
            ("pressure", self.pressure_mpa.as_ref()),
        ];
        for (name, ch) in chans {
            let Some(ch) = ch else { continue };
            if ch.len() != n {
                return bad(format!(
                    "{name} channel has {} samples, time has {n}",
                    ch.len()
                ));
            }
            if let Some(i) = ch.iter().position(|x| !x.is_finite()) {
                return bad(format!("non-finite {name} at sample {i}"));
            }
        }
        if let Some(i) = self.t_s.iter().position(|x| !x.is_finite()) {
            return bad(format!("non-finite time at sample {i}"));
        }
        if let Some(i) = self.t_s.windows(2).position(|w| w[1] <= w[0]) {
            return bad(format!("time not increasing at sample {}", i + 1));
        }
        if let Some(i) = self.v_kmh.iter().position(|&v| v < 0.0) {
            return bad(format!("negative speed at sample {i}"));
        }
        if let Some(i) = self.pedal_mm.iter().flatten().position(|&p| p < 0.0) {
            return bad(format!("negative pedal travel at sample {i}"));
        }
        Ok(())
    }
}

/// A skipped row: where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct RowWarning {
    pub file: String,
    pub line: usize,
    pub reason: String,
}

impl std::fmt::Display for RowWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.reason)
    }
}

/// Files to read: each path itself, or the `.txt`/`.csv` files of a directory (sorted by name).
pub fn collect_inputs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, ConditionsError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let rd = std::fs::read_dir(p).map_err(|e| ConditionsError::io(p, e))?;
            let mut files: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.is_file()
                        && matches!(
                            f.extension().and_then(|x| x.to_str()).map(str::to_ascii_lowercase),
                            Some(ref x) if x == "txt" || x == "csv"
                        )
                })
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(ConditionsError::Input(format!(
                    "{}: no .txt or .csv files in directory",
                    p.display()
                )));
            }
            out.extend(files);
        } else if p.is_file() {
            out.push(p.clone());
        } else {
            return Err(ConditionsError::Input(format!(
                "{}: no such file",
                p.display()
            )));
        }
    }
    Ok(out)
}

/// Reads one log file: its trips (one [`Log`] each, see [`parse_log`]) and skipped rows.
pub fn read_log(
    path: &Path,
    format: LogFormat,
) -> Result<(Vec<Log>, Vec<RowWarning>), ConditionsError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConditionsError::io(path, e))?;
    parse_log(&path.display().to_string(), &text, format)
}

fn first_data_line(text: &str) -> Option<&str> {
    text.lines().map(str::trim).find(|l| !l.is_empty())
}

/// Parses the text of one log file (`name` is used in messages) into its trips, in file order:
/// a row whose time is before the previous kept row's starts a new trip. The first trip is
/// named `name`, trip i ≥ 2 `"{name} trip i (line L)"`, L being the file line it starts at.
pub fn parse_log(
    name: &str,
    text: &str,
    format: LogFormat,
) -> Result<(Vec<Log>, Vec<RowWarning>), ConditionsError> {
    let fmt = match format {
        LogFormat::Auto => match first_data_line(text) {
            Some(l)
                if l.chars()
                    .any(|c| c.is_ascii_alphabetic() && c != 'e' && c != 'E') =>
            {
                LogFormat::Csv
            }
            _ => LogFormat::Keskin,
        },
        LogFormat::Advisor => LogFormat::Csv,
        f => f,
    };
    match fmt {
        LogFormat::Csv => parse_csv(name, text),
        _ => parse_columns(name, text),
    }
}

/// Accumulates rows, enforcing the row policy; `log` is the trip being read.
struct Builder {
    file: String,
    log: Log,
    trips: Vec<Log>,
    warnings: Vec<RowWarning>,
}

impl Builder {
    fn new(name: &str, a: bool, pedal: bool, pressure: bool) -> Self {
        Self {
            file: name.to_string(),
            log: Log {
                name: name.to_string(),
                a_mps2: a.then(Vec::new),
                pedal_mm: pedal.then(Vec::new),
                pressure_mpa: pressure.then(Vec::new),
                ..Log::default()
            },
            trips: Vec::new(),
            warnings: Vec::new(),
        }
    }
    fn warn(&mut self, line: usize, reason: String) {
        self.warnings.push(RowWarning {
            file: self.file.clone(),
            line,
            reason,
        });
    }
    /// Closes the current trip and starts the next one at file line `line`.
    fn new_trip(&mut self, line: usize) {
        let name = format!("{} trip {} (line {line})", self.file, self.trips.len() + 2);
        let empty = |c: &Option<Vec<f64>>| c.as_ref().map(|_| Vec::new());
        let next = Log {
            name,
            a_mps2: empty(&self.log.a_mps2),
            pedal_mm: empty(&self.log.pedal_mm),
            pressure_mpa: empty(&self.log.pressure_mpa),
            ..Log::default()
        };
        self.trips.push(std::mem::replace(&mut self.log, next));
    }
    /// `vals` = [t, v, a?, pedal?, pressure?] in the order of the present channels.
    fn push(&mut self, line: usize, t: f64, v: f64, rest: [Option<f64>; 3]) {
        if !t.is_finite() || !v.is_finite() || rest.iter().flatten().any(|x| !x.is_finite()) {
            return self.warn(line, "non-finite value".into());
        }
        if v < 0.0 {
            return self.warn(line, format!("negative speed {v} km/h"));
        }
        if let Some(p) = rest[1]
            && p < 0.0
        {
            return self.warn(line, format!("negative pedal travel {p} mm"));
        }
        match self.log.t_s.last() {
            Some(&last) if t == last => {
                return self.warn(line, format!("time {t} s repeats the previous row's"));
            }
            Some(&last) if t < last => self.new_trip(line),
            _ => {}
        }
        self.log.t_s.push(t);
        self.log.v_kmh.push(v);
        for (ch, x) in [
            &mut self.log.a_mps2,
            &mut self.log.pedal_mm,
            &mut self.log.pressure_mpa,
        ]
        .into_iter()
        .zip(rest)
        {
            if let (Some(c), Some(x)) = (ch.as_mut(), x) {
                c.push(x);
            }
        }
    }
    fn finish(mut self) -> Result<(Vec<Log>, Vec<RowWarning>), ConditionsError> {
        self.trips.push(self.log);
        let rows: usize = self.trips.iter().map(Log::len).sum();
        if rows < 2 {
            return Err(ConditionsError::Input(format!(
                "{}: fewer than two usable rows ({} skipped)",
                self.file,
                self.warnings.len()
            )));
        }
        Ok((self.trips, self.warnings))
    }
}

/// A number cell of either text format: trimmed, Rust's f64 syntax.
pub(crate) fn parse_num(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok()
}

/// Column names of the named-column CSV (also `sealdrag assess --trace`).
pub(crate) const COL_TIME: &str = "time_s";
pub(crate) const COL_PEDAL: &str = "pedal_mm";
pub(crate) const COL_PRESSURE: &str = "pressure_mpa";

/// The named-column CSV convention, shared with `sealdrag assess --trace`: blank lines are
/// skipped, the first other line is the header, names are trimmed and compared without case,
/// fields are split at commas. The lines come with their 1-based file line numbers.
pub(crate) fn csv_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty())
}

/// The column names of a header line (see [`csv_lines`]).
pub(crate) fn csv_columns(header: &str) -> Vec<String> {
    header
        .split(',')
        .map(|s| s.trim().to_ascii_lowercase())
        .collect()
}

/// Whitespace (or comma) separated numeric columns t, v\[, a\] without a header.
fn parse_columns(name: &str, text: &str) -> Result<(Vec<Log>, Vec<RowWarning>), ConditionsError> {
    let ncols = first_data_line(text)
        .map(|l| {
            l.split(|c: char| c.is_whitespace() || c == ',')
                .filter(|s| !s.is_empty())
                .count()
        })
        .unwrap_or(0);
    if !(2..=3).contains(&ncols) {
        return Err(ConditionsError::Input(format!(
            "{name}: expected 2 or 3 columns (t [s], v [km/h][, a [m/s²]]), found {ncols}"
        )));
    }
    let mut b = Builder::new(name, ncols == 3, false, false);
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() {
            continue;
        }
        let f: Vec<&str> = l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .collect();
        if f.len() != ncols {
            b.warn(i + 1, format!("{} fields, expected {ncols}", f.len()));
            continue;
        }
        let nums: Option<Vec<f64>> = f.iter().map(|s| parse_num(s)).collect();
        let Some(n) = nums else {
            b.warn(i + 1, format!("non-numeric field in '{l}'"));
            continue;
        };
        b.push(i + 1, n[0], n[1], [n.get(2).copied(), None, None]);
    }
    b.finish()
}

/// CSV with a header of named columns.
fn parse_csv(name: &str, text: &str) -> Result<(Vec<Log>, Vec<RowWarning>), ConditionsError> {
    let mut lines = csv_lines(text);
    let Some((_, header)) = lines.next() else {
        return Err(ConditionsError::Input(format!("{name}: empty file")));
    };
    let cols = csv_columns(header);
    let find = |n: &str| cols.iter().position(|c| c == n);
    let (Some(it), Some(iv)) = (find(COL_TIME), find("speed_kmh")) else {
        return Err(ConditionsError::Input(format!(
            "{name}: header must name time_s and speed_kmh (found: {header})"
        )));
    };
    let opt = [find("accel_mps2"), find(COL_PEDAL), find(COL_PRESSURE)];
    let mut b = Builder::new(name, opt[0].is_some(), opt[1].is_some(), opt[2].is_some());
    for (line_no, line) in lines {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != cols.len() {
            b.warn(
                line_no,
                format!("{} fields, expected {}", f.len(), cols.len()),
            );
            continue;
        }
        let get = |j: usize| parse_num(f[j]);
        let (Some(t), Some(v)) = (get(it), get(iv)) else {
            b.warn(line_no, "non-numeric time or speed".into());
            continue;
        };
        let mut rest = [None; 3];
        let mut bad = false;
        for (r, c) in rest.iter_mut().zip(opt) {
            if let Some(j) = c {
                match get(j) {
                    Some(x) => *r = Some(x),
                    None => bad = true,
                }
            }
        }
        if bad {
            b.warn(line_no, "non-numeric optional channel".into());
            continue;
        }
        b.push(line_no, t, v, rest);
    }
    b.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keskin_and_bad_rows() {
        let txt = "0 0.0 0.00\n1 3.6 1.00\n1 4.0 0.5\nx 1 2\n2 -1 0\n3 7.2 1.0\n\n4 9 nan\n";
        let (trips, w) = parse_log("k.txt", txt, LogFormat::Auto).unwrap();
        assert_eq!(trips.len(), 1);
        let log = &trips[0];
        assert_eq!(log.t_s, vec![0.0, 1.0, 3.0]);
        assert_eq!(log.a_mps2.as_ref().unwrap(), &vec![0.0, 1.0, 1.0]);
        let lines: Vec<usize> = w.iter().map(|w| w.line).collect();
        assert_eq!(lines, vec![3, 4, 5, 8]);
        assert!(w[0].to_string().starts_with("k.txt:3: time"));
    }

    #[test]
    fn csv_named_columns() {
        let txt = "speed_kmh,time_s,pedal_mm\n10,0,0\n12,0.5,3\n14,1.0,abc\n16,1.5,4\n";
        let (mut trips, w) = parse_log("c.csv", txt, LogFormat::Auto).unwrap();
        let log = trips.pop().unwrap();
        assert!(trips.is_empty());
        assert_eq!(log.t_s, vec![0.0, 0.5, 1.5]);
        assert_eq!(log.v_kmh, vec![10.0, 12.0, 16.0]);
        assert_eq!(log.pedal_mm.unwrap(), vec![0.0, 3.0, 4.0]);
        assert!(log.a_mps2.is_none());
        assert_eq!(w.len(), 1);
        assert!(parse_log("c.csv", "time,v\n0,1\n", LogFormat::Csv).is_err());
        assert!(parse_log("c.txt", "0 1\n", LogFormat::Keskin).is_err());
    }

    // Time going back starts a new trip (every later row kept, channels carried over); a
    // repeated time is one skipped row; the trips are named by the line they start at.
    #[test]
    fn time_restart_starts_a_trip() {
        let txt = "time_s,speed_kmh,pedal_mm\n0,10,1\n1,11,2\n2,12,3\n\
                   0,20,4\n1,21,5\n1,22,6\n0.5,30,7\n";
        let (trips, w) = parse_log("m.csv", txt, LogFormat::Auto).unwrap();
        let t: Vec<&[f64]> = trips.iter().map(|l| &l.t_s[..]).collect();
        assert_eq!(t, vec![&[0.0, 1.0, 2.0][..], &[0.0, 1.0], &[0.5]]);
        assert_eq!(trips[1].v_kmh, vec![20.0, 21.0]);
        assert_eq!(trips[2].pedal_mm.as_deref(), Some(&[7.0][..]));
        let names: Vec<&str> = trips.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(
            names,
            ["m.csv", "m.csv trip 2 (line 5)", "m.csv trip 3 (line 8)"]
        );
        assert_eq!(w.len(), 1);
        assert_eq!(
            w[0].to_string(),
            "m.csv:7: time 1 s repeats the previous row's"
        );
        // The row count needed is per file: one row in each of two trips is enough.
        assert_eq!(
            parse_log("k", "5 1\n0 1\n", LogFormat::Keskin)
                .unwrap()
                .0
                .len(),
            2
        );
        assert!(parse_log("k", "5 1\n5 1\n", LogFormat::Keskin).is_err());
    }
}
