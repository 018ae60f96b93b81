//! The track scan: which pending track groups some track satisfies.
//!
//! Tracks go in chunks of [`CHUNK`], column by column (each column's look-up
//! stays in registers over the chunk; bools and enums first): each track
//! ANDs its cell's group set into its own, which starts as the groups still
//! to do. Then, track by track, the groups a track satisfies move from to
//! do to found, and the scan stops after a chunk once nothing is left to
//! do. For the first [`KEPT_TRACKS`] tracks it keeps the groups each was the
//! first to satisfy, so that the witness is read off them.
//!
//! A group set is a fixed-size array of up to 8 words, held in registers;
//! wider sets are scanned 8 words at a time. When the set is scanned whole
//! its width is a compile-time constant.

use crate::Percept;
use crate::column::Column;
use crate::program::Program;
use alloc::{vec, vec::Vec};

/// Tracks scanned together.
const CHUNK: usize = 16;

/// The tracks whose group sets a scan keeps for the witness; the witness
/// among later tracks (percepts rarely have that many) is looked up.
const KEPT_TRACKS: usize = 32;

/// The scan's working memory, sized for one program.
#[derive(Clone, Debug)]
pub(crate) struct Memory {
    /// Per kept track, the pending groups it satisfies (`words` words each).
    kept_sets: Vec<u64>,
    words: usize,
    /// How many tracks `kept_sets` holds.
    kept: usize,
}

impl Memory {
    pub fn new(program: &Program) -> Memory {
        let words = program.groups.words;
        Memory {
            kept_sets: vec![0; words * KEPT_TRACKS],
            words,
            kept: 0,
        }
    }

    pub fn fits(&self, program: &Program) -> bool {
        self.words == program.groups.words
    }

    /// Forgets the last scan.
    pub fn clear(&mut self) {
        self.kept = 0;
    }

    /// How many tracks the last scan kept.
    pub fn kept(&self) -> usize {
        self.kept
    }

    /// Whether kept track `t` satisfies group bit `bit` (pending at the scan).
    pub fn satisfies(&self, t: usize, bit: usize) -> bool {
        crate::bitset::contains(&self.kept_sets[t * self.words..(t + 1) * self.words], bit)
    }
}

/// Finds the groups among `pending` that some track of `percept` satisfies,
/// into `satisfied`, keeping the first tracks' sets in `memory`.
pub(crate) fn tracks(
    program: &Program,
    percept: &Percept,
    pending: &[u64],
    satisfied: &mut [u64],
    memory: &mut Memory,
) {
    let mut run = Run {
        program,
        percept,
        pending,
        satisfied,
        memory,
    };
    // Up to 8 words: one scan, its cell width a constant; wider sets in
    // parts of up to 8 words.
    match pending.len() {
        0 => {}
        1 => run.words::<1, true>(0),
        2 => run.words::<2, true>(0),
        3 => run.words::<3, true>(0),
        4 => run.words::<4, true>(0),
        5 => run.words::<5, true>(0),
        6 => run.words::<6, true>(0),
        7 => run.words::<7, true>(0),
        8 => run.words::<8, true>(0),
        g => {
            for at in (0..g).step_by(8) {
                match g - at {
                    1 => run.words::<1, false>(at),
                    2 => run.words::<2, false>(at),
                    3 => run.words::<3, false>(at),
                    4 => run.words::<4, false>(at),
                    5 => run.words::<5, false>(at),
                    6 => run.words::<6, false>(at),
                    7 => run.words::<7, false>(at),
                    _ => run.words::<8, false>(at),
                }
            }
        }
    }
}

/// What the scans of a decision read and fill.
struct Run<'a> {
    program: &'a Program,
    percept: &'a Percept,
    pending: &'a [u64],
    satisfied: &'a mut [u64],
    memory: &'a mut Memory,
}

impl Run<'_> {
    /// Scans words `at..at + W` of the group sets; `WHOLE` if they are all.
    #[inline(always)]
    fn words<const W: usize, const WHOLE: bool>(&mut self, at: usize) {
        let mut scan = Scan::<W, WHOLE> {
            columns: &self.program.table.track,
            values: self.percept.track_values(),
            stride: self.percept.stride(),
            n: self.percept.n_tracks(),
            width: self.memory.words,
            at,
            todo: self.pending[at..at + W].try_into().expect("W words"),
            found: [0; W],
            kept_sets: &mut self.memory.kept_sets,
            scanned: 0,
        };
        scan.run(self.program);
        self.satisfied[at..at + W].copy_from_slice(&scan.found);
        let kept = &mut self.memory.kept;
        *kept = (*kept).max(scan.scanned.min(KEPT_TRACKS));
    }
}

/// One scan of `W` words of the group sets: its inputs and results. `WHOLE`
/// when they are all the words (`width == W`, `at == 0`).
struct Scan<'a, const W: usize, const WHOLE: bool> {
    columns: &'a [Column],
    /// The percept's track values, track after track.
    values: &'a [f64],
    /// Values per track.
    stride: usize,
    /// The number of tracks.
    n: usize,
    /// Words per group set, and the first word scanned.
    width: usize,
    at: usize,
    /// The groups not yet satisfied.
    todo: [u64; W],
    /// The groups satisfied.
    found: [u64; W],
    kept_sets: &'a mut [u64],
    /// How many tracks were scanned.
    scanned: usize,
}

impl<const W: usize, const WHOLE: bool> Scan<'_, W, WHOLE> {
    /// Track `t`, whose cells' groups are `set`, satisfies the groups of
    /// `set` still to do: they move from `todo` to `found`, and are kept as
    /// what track `t` was the first to satisfy.
    #[inline(always)]
    fn record(&mut self, t: usize, set: [u64; W]) {
        let mut first = set;
        for ((f, t), h) in self.found.iter_mut().zip(&mut self.todo).zip(&mut first) {
            *h &= *t;
            *f |= *h;
            *t &= !*h;
        }
        if t < KEPT_TRACKS {
            let o = if WHOLE {
                t * W
            } else {
                t * self.width + self.at
            };
            self.kept_sets[o..o + W].copy_from_slice(&first);
        }
        self.scanned = t + 1;
    }

    /// The `W` words of cell `cell` of column `c` that this scan reads.
    #[inline(always)]
    fn cell(&self, c: &Column, cell: usize) -> [u64; W] {
        if WHOLE {
            c.cells.as_chunks::<W>().0[cell]
        } else {
            let o = cell * self.width + self.at;
            c.cells[o..o + W].try_into().expect("W words")
        }
    }

    /// Scans the tracks.
    #[inline(always)]
    fn run(&mut self, program: &Program) {
        let mut here = [[0u64; W]; CHUNK];
        let mut t0 = 0;
        while t0 < self.n && self.todo != [0; W] {
            let len = (self.n - t0).min(CHUNK);
            let here = &mut here[..len];
            here.fill(self.todo);
            let column = |c: &Column| {
                let f = t0 * self.stride + c.feature as usize;
                let stride = self.stride;
                let values = &self.values[f..];
                (0..len).map(move |k| &values[k * stride])
            };
            for &i in &program.value_columns {
                let c = &self.columns[i];
                self.and_cells(here, c, column(c), |v| c.locate_value(v));
            }
            for &i in &program.number_columns {
                let c = &self.columns[i];
                let finder = c.buckets.finder();
                if let Some(sums) = finder.clamped() {
                    self.and_cells(here, c, column(c), |v| finder.locate_clamped(v, sums));
                } else {
                    self.and_cells(here, c, column(c), |v| finder.locate(v));
                }
            }
            for (k, h) in here.iter().enumerate() {
                self.record(t0 + k, *h);
            }
            t0 += here.len();
        }
    }

    /// ANDs into each track's set of `here` the cell of column `c` that
    /// `locate` finds for its value.
    #[inline(always)]
    fn and_cells<'v>(
        &self,
        here: &mut [[u64; W]],
        c: &Column,
        values: impl Iterator<Item = &'v f64>,
        locate: impl Fn(f64) -> usize,
    ) {
        for (h, &v) in here.iter_mut().zip(values) {
            let bits = self.cell(c, locate(v));
            h.iter_mut().zip(bits).for_each(|(h, b)| *h &= b);
        }
    }
}
