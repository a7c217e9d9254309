//! Reading a log: its header checked for the robot, then its samples one at a time, in
//! constant memory and without allocating per row.

use super::error::{LogError, LogErrorKind};
use super::header::Columns;
use super::records::{RecordError, Records};
use super::{LogSample, MAX_LINE_BYTES, STEP_TOLERANCE};
use std::io::Read;
use std::path::Path;

/// A log being read, sample by sample: see the [module](super) documentation for the format.
///
/// [`new`](Self::new) reads the header and the first two rows (the nominal step is their
/// interval); [`read_sample`](Self::read_sample), or the reader as an iterator, then yields
/// every sample in order, checked, and ends at the first error. The reader holds one row at a
/// time: memory stays the same whatever the log's length.
#[derive(Debug)]
pub struct LogReader<R, const N: usize> {
    /// The log's name in messages.
    file: String,
    /// The rows, parsed one at a time into buffers reused.
    records: Records<R>,
    /// Where the robot's columns are.
    columns: Columns<N>,
    /// The nominal step t₁ − t₀ \[s\].
    nominal: f64,
    /// The first two samples, read by `new`, with their lines, until they are yielded.
    ahead: [Option<(u64, LogSample<N>)>; 2],
    /// The time of the last row read \[s\].
    previous_t: f64,
    /// The line of the last row read (the header's is 1).
    read_line: u64,
    /// The line of the last sample yielded (1 before the first).
    line: u64,
    /// Whether the log ended or failed.
    done: bool,
}

impl<const N: usize> LogReader<std::fs::File, N> {
    /// Opens the log at `path` (a regular file: a named pipe, a device or a folder is refused
    /// unopened, [`crate::input::open_regular`]), named by its path in messages, and reads its
    /// header and first two rows.
    pub fn open(path: &Path) -> Result<Self, LogError> {
        let file = path.display().to_string();
        match crate::input::open_regular(path) {
            Ok(reader) => LogReader::new(reader, file),
            Err(error) => Err(LogError {
                file,
                line: None,
                kind: LogErrorKind::Open(error),
            }),
        }
    }
}

impl<R: Read, const N: usize> LogReader<R, N> {
    /// A reader of the log that `reader` yields, named `file` in messages (its path). Reads and
    /// checks the header for an N-joint robot, then the first two rows: they give the nominal
    /// step. `reader` is read through a buffer of its own (give it unbuffered).
    pub fn new(reader: R, file: impl Into<String>) -> Result<Self, LogError> {
        let mut log = LogReader {
            file: file.into(),
            records: Records::new(reader),
            columns: Columns {
                t: 0,
                q: [0; N],
                tau: [0; N],
                qd: None,
                names: Vec::new(),
            },
            nominal: 0.0,
            ahead: [None, None],
            previous_t: 0.0,
            read_line: 0,
            line: 1,
            done: false,
        };
        if !log.read_record()? {
            return Err(log.error(None, LogErrorKind::Empty(N)));
        }
        let names = log
            .records
            .iter()
            .map(|name| String::from_utf8_lossy(name.trim_ascii()).into_owned())
            .collect();
        log.columns = Columns::new(names).map_err(|kind| log.error(Some(log.read_line), kind))?;
        let too_few = |log: &Self, rows| log.error(None, LogErrorKind::TooFewRows(rows));
        let mut first = log.read_row()?.ok_or_else(|| too_few(&log, 0))?;
        let mut second = log.read_row()?.ok_or_else(|| too_few(&log, 1))?;
        let (line, t) = (second.0, second.1.t);
        let nominal = t - first.1.t;
        if nominal <= 0.0 {
            let kind = LogErrorKind::NotIncreasing {
                t,
                previous: first.1.t,
            };
            return Err(log.error(Some(line), kind));
        }
        if !(nominal.is_finite() && (1.0 / nominal).is_finite()) {
            return Err(log.error(Some(line), LogErrorKind::UnusableStep(nominal)));
        }
        first.1.dt = nominal;
        second.1.dt = nominal;
        log.nominal = nominal;
        log.previous_t = t;
        log.ahead = [Some(first), Some(second)];
        Ok(log)
    }

    /// The log's name in messages.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Whether the log has the measured velocity `qd1` … `qdN`.
    pub fn has_velocity(&self) -> bool {
        self.columns.qd.is_some()
    }

    /// The nominal step Δt₀ = t₁ − t₀ \[s\].
    pub fn nominal_dt(&self) -> f64 {
        self.nominal
    }

    /// The nominal sample rate 1/Δt₀ \[Hz\].
    pub fn nominal_rate_hz(&self) -> f64 {
        1.0 / self.nominal
    }

    /// The line of the sample last yielded (the header's, 1, before the first): how far the
    /// log has been read, and where a consumer's error about the sample is.
    pub fn line(&self) -> u64 {
        self.line
    }

    /// The bytes of the log read so far (a row or two ahead of [`line`](Self::line)).
    pub fn bytes_read(&self) -> u64 {
        self.records.bytes()
    }

    /// The next sample, `None` at the end of the log, or what is wrong with its row. After an
    /// error or the end, `None`.
    pub fn read_sample(&mut self) -> Result<Option<LogSample<N>>, LogError> {
        if self.done {
            return Ok(None);
        }
        let next = self.next_sample();
        if !matches!(next, Ok(Some(_))) {
            self.done = true;
        }
        next
    }

    /// The next sample, checked.
    fn next_sample(&mut self) -> Result<Option<LogSample<N>>, LogError> {
        if let Some((line, sample)) = self.ahead.iter_mut().find_map(Option::take) {
            self.line = line;
            return Ok(Some(sample));
        }
        let Some((line, mut sample)) = self.read_row()? else {
            return Ok(None);
        };
        // Finite times: their difference is never NaN.
        let dt = sample.t - self.previous_t;
        if dt <= 0.0 {
            let kind = LogErrorKind::NotIncreasing {
                t: sample.t,
                previous: self.previous_t,
            };
            return Err(self.error(Some(line), kind));
        }
        if (dt - self.nominal).abs() > STEP_TOLERANCE * self.nominal {
            let kind = LogErrorKind::Step {
                dt,
                nominal: self.nominal,
            };
            return Err(self.error(Some(line), kind));
        }
        self.previous_t = sample.t;
        sample.dt = dt;
        self.line = line;
        Ok(Some(sample))
    }

    /// Reads the next record; `false` at the end of the log.
    fn read_record(&mut self) -> Result<bool, LogError> {
        match self.records.read() {
            Ok(Some(line)) => {
                self.read_line = line;
                Ok(true)
            }
            Ok(None) => Ok(false),
            Err(RecordError::Io(line, error)) => {
                Err(self.error(Some(line), LogErrorKind::Read(error)))
            }
            Err(RecordError::TooLong(line)) => {
                Err(self.error(Some(line), LogErrorKind::LineTooLong(MAX_LINE_BYTES)))
            }
        }
    }

    /// The next row, parsed (its `dt` still 0), with its line; `None` at the end of the log.
    fn read_row(&mut self) -> Result<Option<(u64, LogSample<N>)>, LogError> {
        if !self.read_record()? {
            return Ok(None);
        }
        let line = self.read_line;
        let sample =
            parse_row(&self.records, &self.columns).map_err(|kind| self.error(Some(line), kind))?;
        Ok(Some((line, sample)))
    }

    /// An error of this log at `line`.
    fn error(&self, line: Option<u64>, kind: LogErrorKind) -> LogError {
        LogError {
            file: self.file.clone(),
            line,
            kind,
        }
    }
}

impl<R: Read, const N: usize> Iterator for LogReader<R, N> {
    type Item = Result<LogSample<N>, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.read_sample().transpose()
    }
}

impl<R: Read, const N: usize> std::iter::FusedIterator for LogReader<R, N> {}

/// The sample of `record` (its `dt` 0), or what is wrong with it.
fn parse_row<R, const N: usize>(
    record: &Records<R>,
    columns: &Columns<N>,
) -> Result<LogSample<N>, LogErrorKind> {
    let expected = columns.names.len();
    if record.len() < expected {
        return Err(LogErrorKind::TooFewFields {
            fields: record.len(),
            expected,
            column: columns.names[record.len()].clone(),
        });
    }
    if record.len() > expected {
        return Err(LogErrorKind::TooManyFields {
            fields: record.len(),
            expected,
        });
    }
    let number = |field: usize| number(record, field, columns);
    let values = |fields: &[usize; N]| {
        let mut values = [0.0; N];
        for (value, &field) in values.iter_mut().zip(fields) {
            *value = number(field)?;
        }
        Ok::<_, LogErrorKind>(values)
    };
    Ok(LogSample {
        t: number(columns.t)?,
        dt: 0.0,
        q: values(&columns.q)?,
        tau: values(&columns.tau)?,
        qd: columns.qd.as_ref().map(values).transpose()?,
    })
}

/// The number in field `field` of `record` (spaces around it allowed), or why it is none.
fn number<R, const N: usize>(
    record: &Records<R>,
    field: usize,
    columns: &Columns<N>,
) -> Result<f64, LogErrorKind> {
    let bytes = record.get(field).trim_ascii();
    // What `str::parse::<f64>` takes (a decimal or `inf`/`nan`, a sign, an exponent), read from
    // the bytes without a UTF-8 check first.
    let value = fast_float2::parse::<f64, _>(bytes).ok();
    let column = || columns.names[field].clone();
    let written = || String::from_utf8_lossy(bytes).into_owned();
    match value {
        Some(value) if value.is_finite() => Ok(value),
        Some(_) => Err(LogErrorKind::NotFinite {
            column: column(),
            value: written(),
        }),
        None => Err(LogErrorKind::NotANumber {
            column: column(),
            value: written(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes parser takes what `str::parse::<f64>` takes, to the same value, and refuses
    /// what it refuses.
    #[test]
    fn numbers_read_as_str_parse_reads_them() {
        let cases = [
            "1",
            "-1",
            "+1",
            "1.",
            ".5",
            "-.5",
            "1e5",
            "1E-5",
            "1e+5",
            "00012",
            "-0",
            "0.1",
            "3.141592653589793",
            "1e400",
            "1e-400",
            "4.9e-324",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "Infinity",
            "NaN",
            "nan",
            "-nan",
            "1e",
            "e1",
            "",
            ".",
            "-",
            "+",
            "1.2.3",
            "0x10",
            "1_0",
            "--1",
            "1e+",
            "1,5",
            "١",
            "1f",
            "∞",
        ];
        for case in cases {
            let std = case.parse::<f64>().ok();
            let ours = fast_float2::parse::<f64, _>(case.as_bytes()).ok();
            let same = match (std, ours) {
                (Some(a), Some(b)) => a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                (None, None) => true,
                _ => false,
            };
            assert!(same, "`{case}`: str::parse {std:?}, ours {ours:?}");
        }
    }

    /// Every sample of `text` with its line, or the first error.
    fn read<const N: usize>(text: &[u8]) -> Result<Vec<(u64, LogSample<N>)>, String> {
        let mut log = LogReader::<_, N>::new(text, "x.csv").map_err(|e| e.to_string())?;
        let mut samples = Vec::new();
        while let Some(sample) = log.read_sample().map_err(|e| e.to_string())? {
            samples.push((log.line(), sample));
        }
        Ok(samples)
    }

    fn sample(t: f64, dt: f64, q: f64, tau: f64) -> LogSample<1> {
        LogSample {
            t,
            dt,
            q: [q],
            tau: [tau],
            qd: None,
        }
    }

    #[test]
    fn crlf_a_byte_order_mark_spaces_blank_lines_and_quoted_extra_columns_are_read() {
        let text = "\u{feff}t , q1,note,tau1\r\n0, 1.5 ,\"a, b\",-2\r\n\r\n0.5,2,\"two\r\nlines\",3e-3\r\n1.1,4,,5";
        assert_eq!(
            read::<1>(text.as_bytes()).unwrap(),
            [
                (2, sample(0.0, 0.5, 1.5, -2.0)),
                (4, sample(0.5, 0.5, 2.0, 3e-3)),
                (6, sample(1.1, 1.1 - 0.5, 4.0, 5.0)),
            ]
        );
        // A trailing line break, and blank lines before the header, which keeps its line.
        let text = "\n\nt,q1,tau1\n0,1,2\n0.1,1,2\n\n";
        let samples = read::<1>(text.as_bytes()).unwrap();
        assert_eq!(
            samples.iter().map(|(line, _)| *line).collect::<Vec<_>>(),
            [4, 5]
        );
        assert_eq!(
            read::<1>(b"\n\nt,q1\n0,1\n").unwrap_err(),
            "log `x.csv`, line 3: no column `tau1`: a log of a 1-joint robot has the columns t, q1, tau1 and optionally qd1"
        );
        assert_eq!(
            read::<1>(b"t,q1,tau1\n0,1,2\n0.1,1,2\n\n0.2,1,\"2\n\"\n0.3,x,2").unwrap_err(),
            "log `x.csv`, line 7: column `q1`: `x` is not a number"
        );
    }

    #[test]
    fn the_step_is_the_first_interval_and_each_sample_has_its_own() {
        let text = "t,q1,tau1,qd1\n10,0,0,7\n10.002,0,0,7\n10.005,0,0,7\n10.0061,0,0,7\n";
        let mut log = LogReader::<_, 1>::new(text.as_bytes(), "x.csv").unwrap();
        assert!(log.has_velocity());
        assert_eq!(log.file(), "x.csv");
        assert_eq!(log.nominal_dt(), 10.002 - 10.0);
        assert_eq!(log.nominal_rate_hz(), 1.0 / (10.002 - 10.0));
        assert_eq!(log.line(), 1);
        let samples: Vec<LogSample<1>> = log.by_ref().map(Result::unwrap).collect();
        assert_eq!(
            samples.iter().map(|s| s.dt).collect::<Vec<_>>(),
            [
                10.002 - 10.0,
                10.002 - 10.0,
                10.005 - 10.002,
                10.0061 - 10.005
            ]
        );
        assert!(samples.iter().all(|s| s.qd == Some([7.0])));
        assert_eq!(log.line(), 5);
        assert_eq!(log.bytes_read(), text.len() as u64);
    }

    #[test]
    fn after_an_error_the_reader_ends() {
        let text = "t,q1,tau1\n0,0,0\n1,0,0\n3,0,0\n4,0,0\n";
        let mut log = LogReader::<_, 1>::new(text.as_bytes(), "x.csv").unwrap();
        assert!(log.next().unwrap().is_ok());
        assert!(log.next().unwrap().is_ok());
        let error = log.next().unwrap().unwrap_err();
        assert_eq!(error.line, Some(4));
        assert!(matches!(error.kind, LogErrorKind::Step { .. }), "{error}");
        assert!(log.next().is_none());
        assert_eq!(log.line(), 3, "the last sample yielded");
    }

    /// A file with no line break is refused at the limit, not read into memory whole.
    #[test]
    fn a_line_beyond_the_limit_is_refused() {
        let mut text = b"t,q1,tau1\n0,0,0\n0.1,0,0\n0.2,".to_vec();
        text.resize(text.len() + MAX_LINE_BYTES + 1, b'1');
        let mut log = LogReader::<_, 1>::new(text.as_slice(), "x.csv").unwrap();
        let errors: Vec<String> = log
            .by_ref()
            .filter_map(Result::err)
            .map(|e| e.to_string())
            .collect();
        assert_eq!(
            errors,
            [format!(
                "log `x.csv`, line 4: longer than {MAX_LINE_BYTES} bytes: not a log (a row of 7 joints with every digit is under 600 bytes)"
            )]
        );
        // Just below the limit, a long line is only a bad number.
        let mut text = b"t,q1,tau1\n0,0,0\n0.1,0,0\n0.2,0,".to_vec();
        text.resize(text.len() + MAX_LINE_BYTES - 20, b'1');
        text.extend_from_slice(b"x\n");
        let error = read::<1>(&text).unwrap_err();
        assert!(
            error.starts_with("log `x.csv`, line 4: column `tau1`: `1111"),
            "{error}"
        );
    }

    /// A reader whose source fails after `text`.
    struct Failing(&'static [u8]);

    impl Read for Failing {
        fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
            if self.0.is_empty() {
                return Err(std::io::Error::other("the disk went away"));
            }
            let n = buffer.len().min(self.0.len());
            buffer[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    #[test]
    fn a_failing_source_is_an_error_naming_the_line_being_read() {
        let mut log =
            LogReader::<_, 1>::new(Failing(b"t,q1,tau1\n0,0,0\n0.1,0,0\n0.2"), "x.csv").unwrap();
        let errors: Vec<String> = log
            .by_ref()
            .filter_map(Result::err)
            .map(|e| e.to_string())
            .collect();
        assert_eq!(
            errors,
            ["log `x.csv`, line 4: cannot read it: the disk went away"]
        );
    }
}
