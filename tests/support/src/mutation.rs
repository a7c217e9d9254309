//! Random edits of an input file's text for the fuzzing tests (scenarios, robot descriptions):
//! flipped bytes, deleted, duplicated and truncated lines, swapped numbers and `key = value`
//! values, numbers replaced by extremes, fragments inserted. Every edit is total: an index is
//! taken modulo what the text has, and an edit that does not apply leaves the text unchanged.

use std::ops::Range;

use proptest::prelude::*;

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// XOR a byte with `bits`.
    FlipByte {
        /// The byte (modulo the length).
        at: usize,
        /// The bits flipped.
        bits: u8,
    },
    /// Delete a line.
    DeleteLine(usize),
    /// Duplicate a line.
    DuplicateLine(usize),
    /// Cut the text at a byte.
    Truncate(usize),
    /// Swap two number-like tokens.
    SwapNumbers(usize, usize),
    /// Swap the values of two `key = value` lines.
    SwapValues(usize, usize),
    /// Replace a number by an extreme.
    Extreme {
        /// The number (modulo their count).
        number: usize,
        /// The index into [`Mutator::extremes`].
        with: usize,
    },
    /// Insert a fragment.
    Insert {
        /// The byte (modulo the length).
        at: usize,
        /// The index into [`Mutator::fragments`].
        fragment: usize,
    },
}

/// The edits of one kind of file: the extreme values and the fragments it may receive.
#[derive(Debug, Clone, Copy)]
pub struct Mutator {
    /// Replacements for numbers (`1e309`, `nan`, `""`, …).
    pub extremes: &'static [&'static str],
    /// Text to insert (keys, sections, elements).
    pub fragments: &'static [&'static str],
}

impl Mutator {
    /// Any one edit.
    pub fn mutation(self) -> impl Strategy<Value = Mutation> {
        prop_oneof![
            (any::<usize>(), 1u8..=255).prop_map(|(at, bits)| Mutation::FlipByte { at, bits }),
            any::<usize>().prop_map(Mutation::DeleteLine),
            any::<usize>().prop_map(Mutation::DuplicateLine),
            any::<usize>().prop_map(Mutation::Truncate),
            (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapNumbers(a, b)),
            (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapValues(a, b)),
            (any::<usize>(), 0..self.extremes.len())
                .prop_map(|(number, with)| Mutation::Extreme { number, with }),
            (any::<usize>(), 0..self.fragments.len())
                .prop_map(|(at, fragment)| Mutation::Insert { at, fragment }),
        ]
    }

    /// One of `seeds` after one to four edits.
    pub fn mutated(self, seeds: Vec<String>) -> impl Strategy<Value = String> {
        (
            0..seeds.len(),
            prop::collection::vec(self.mutation(), 1..=4),
        )
            .prop_map(move |(seed, edits)| {
                edits
                    .iter()
                    .fold(seeds[seed].clone(), |text, edit| self.apply(&text, edit))
            })
    }

    /// `text` after `mutation`.
    pub fn apply(self, text: &str, mutation: &Mutation) -> String {
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        let pick = |spans: Vec<Range<usize>>, a: usize, b: usize| {
            if spans.len() < 2 {
                return text.to_owned();
            }
            swap(text, &spans[a % spans.len()], &spans[b % spans.len()])
        };
        match *mutation {
            Mutation::FlipByte { at, bits } => {
                let mut bytes = text.as_bytes().to_vec();
                if !bytes.is_empty() {
                    let at = at % bytes.len();
                    bytes[at] ^= bits;
                }
                String::from_utf8_lossy(&bytes).into_owned()
            }
            Mutation::DeleteLine(at) if !lines.is_empty() => {
                let at = at % lines.len();
                lines
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != at)
                    .map(|(_, l)| *l)
                    .collect()
            }
            Mutation::DuplicateLine(at) if !lines.is_empty() => {
                let at = at % lines.len();
                let mut out: Vec<&str> = lines.clone();
                out.insert(at, lines[at]);
                out.concat()
            }
            Mutation::Truncate(at) => {
                let at = at % (text.len() + 1);
                String::from_utf8_lossy(&text.as_bytes()[..at]).into_owned()
            }
            Mutation::SwapNumbers(a, b) => pick(numbers(text), a, b),
            Mutation::SwapValues(a, b) => pick(values(text), a, b),
            Mutation::Extreme { number, with } => {
                let spans = numbers(text);
                if spans.is_empty() {
                    return text.to_owned();
                }
                let span = spans[number % spans.len()].clone();
                let extreme = self.extremes[with % self.extremes.len()];
                format!("{}{extreme}{}", &text[..span.start], &text[span.end..])
            }
            Mutation::Insert { at, fragment } => {
                let mut at = at % (text.len() + 1);
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                let fragment = self.fragments[fragment % self.fragments.len()];
                format!("{}{fragment}{}", &text[..at], &text[at..])
            }
            Mutation::DeleteLine(_) | Mutation::DuplicateLine(_) => text.to_owned(),
        }
    }
}

/// The byte ranges of the number-like tokens of `text`.
fn numbers(text: &str) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            i += 1;
            while i < bytes.len() && matches!(bytes[i], b'0'..=b'9' | b'.' | b'e' | b'E' | b'-') {
                i += 1;
            }
            spans.push(start..i);
        } else {
            i += 1;
        }
    }
    spans
}

/// The byte ranges of the values of `key = value` lines (up to a comment or the line's end).
fn values(text: &str) -> Vec<Range<usize>> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if !line.trim_start().starts_with('#')
            && let Some(equals) = line.find(" = ")
        {
            let start = equals + 3;
            let end = line[start..]
                .find(" #")
                .map_or(line.trim_end().len(), |i| start + i)
                .max(start);
            spans.push(offset + start..offset + end);
        }
        offset += line.len();
    }
    spans
}

/// `text` with the spans `a` and `b` swapped (unchanged when they overlap).
fn swap(text: &str, a: &Range<usize>, b: &Range<usize>) -> String {
    let (a, b) = if a.start <= b.start { (a, b) } else { (b, a) };
    if a.end > b.start {
        return text.to_owned();
    }
    format!(
        "{}{}{}{}{}",
        &text[..a.start],
        &text[b.clone()],
        &text[a.end..b.start],
        &text[a.clone()],
        &text[b.end..]
    )
}
